# .nan inside a UAV position.
# expect: uavs[0].position: must be a finite 3-vector
# expect-line: 6
name: nan_position
uavs:
  - position: [0, .nan, 10]
    target: [50, 0, 10]
# expect-count: 1
