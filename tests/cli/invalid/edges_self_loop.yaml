# A link from a UAV to itself (a_ii must be 0).
# expect: graph.edges[1]: a self loop (UAV 2 to itself): the diagonal must be 0 (a_ii = 0)
# expect-line: 15
name: edges_self_loop
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  edges:
    - [1, 2, 1]
    - [2, 2, 1]
# expect-count: 1
