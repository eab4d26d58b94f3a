# expect: graph.adjacency[1]: expected a list of 2 numbers (one per UAV), got a list of 3 items
# expect-line: 14
name: adjacency_wrong_size
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
graph:
  adjacency:
    - [0, 1]
    - [1, 0, 0]
# expect-count: 1
