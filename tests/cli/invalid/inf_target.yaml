# -.inf inside a vector.
# expect: uavs[0].target: must be a finite 3-vector
# expect-line: 7
name: inf_target
uavs:
  - position: [0, 0, 10]
    target: [-.inf, 0, 10]
# expect-count: 1
