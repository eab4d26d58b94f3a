# expect: uavs[0].offset: linked UAVs 2 and 1 need an expected distance d_uij > 0, got 0
# expect-line: 7
name: zero_expected_distance
formation: {target: [50, 0, 10]}
uavs:
  - position: [0, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    offset: [0, 0, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
