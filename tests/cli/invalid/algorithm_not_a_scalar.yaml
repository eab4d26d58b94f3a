# Wrong type: a list where the algorithm name (a scalar) belongs.
# expect: algorithm: expected A1, A2, A3, A4, classic_apf, iapf, ref27, iapf_consensus, robust, a3_static_repulsion or ref27_static_repulsion, got a list of 2 items
# expect-line: 5
name: algorithm_not_a_scalar
algorithm: [A1, A4]
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
