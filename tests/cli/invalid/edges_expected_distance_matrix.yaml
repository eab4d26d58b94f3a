# With graph.edges an expected-distance matrix is not accepted (one number, or per link).
# expect: graph.expected_distance: with graph.edges, expected distances are one number for every edge, or each edge's own as its 4th element
# expect-line: 14
name: edges_expected_distance_matrix
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  edges: [[1, 2, 1]]
  expected_distance: [[0, 40], [40, 0]]
# expect-count: 1
