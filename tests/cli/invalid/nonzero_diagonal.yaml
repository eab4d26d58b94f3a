# a_ii != 0.
# expect: graph.adjacency[0][0]: the diagonal must be 0 (a_ii = 0), got 1
# expect-line: 14
name: nonzero_diagonal
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
graph:
  adjacency:
    - [1, 1]
    - [1, 0]
# expect-count: 1
