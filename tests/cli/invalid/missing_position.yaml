# expect: uavs[1].position: required key missing
# expect-line: 9
name: missing_position
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  # the second UAV forgot its start position
  - target: [50, 10, 10]
    offset: [0, 5, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
# expect-count: 1
