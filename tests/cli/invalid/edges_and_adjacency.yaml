# The graph is given either as a matrix or as a list of links, not both.
# expect-count: 1
# expect: graph.edges: give either graph.adjacency (the n x n matrix) or graph.edges (the list of links), not both
# expect-line: 15
name: edges_and_adjacency
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
  edges: [[1, 2, 1]]
