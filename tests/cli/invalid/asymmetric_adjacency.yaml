# expect: graph.adjacency[0][1]: an undirected graph needs a_ij = a_ji, got 2 and 1 at [1][0]
# expect-line: 13
name: asymmetric_adjacency
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
graph:
  adjacency:
    - [0, 2]
    - [1, 0]
# expect-count: 1
