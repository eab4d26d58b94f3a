# graph.expected_distance with the wrong number of columns, one error per row.
# expect-count: 2
# expect: graph.expected_distance[0]: expected a list of 2 numbers (one per UAV), got a list of 3 items
# expect-line: 17
# expect: graph.expected_distance[1]: expected a list of 2 numbers (one per UAV), got a list of 3 items
# expect-line: 17
name: expected_distance_wrong_size
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
  expected_distance: [[0, 10, 10], [10, 0, 10]]
