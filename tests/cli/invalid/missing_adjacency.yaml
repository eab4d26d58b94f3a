# expect: graph.adjacency: required key missing (an 2 x 2 list of lists
# expect-line: 11
name: missing_adjacency
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
graph:
  undirected: true
# expect-count: 1
