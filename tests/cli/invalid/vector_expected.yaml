# expect: uavs[1].target: expected a list of 3 numbers [x, y, z], got a list of 2 items
# expect-line: 11
name: vector_expected
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    offset: [0, 5, 0]
    target:
      [50, 10]
graph:
  adjacency: [[0, 1], [1, 0]]
# expect-count: 1
