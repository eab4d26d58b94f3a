# expect: algorithm: expected A1, A2, A3, A4, classic_apf, iapf, ref27, iapf_consensus, robust, a3_static_repulsion or ref27_static_repulsion, got 'iapf_consensu' (did you mean 'iapf_consensus'?)
# expect-line: 4
name: bad_algorithm
algorithm: iapf_consensu
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
