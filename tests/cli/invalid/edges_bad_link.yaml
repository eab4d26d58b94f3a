# A link is [i, j], [i, j, a_ij] or [i, j, a_ij, d_uij].
# expect: graph.edges[0]: expected a link [i, j, a_ij] or [i, j, a_ij, d_uij]
# expect-line: 14
name: edges_bad_link
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  edges:
    - [1]
# expect-count: 1
