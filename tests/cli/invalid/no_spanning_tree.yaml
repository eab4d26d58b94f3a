# expect: graph.adjacency: the graph has no spanning tree (assumption 3)
# expect-line: 12
name: no_spanning_tree
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
graph:
  adjacency: [[0, 0], [0, 0]]
# expect-count: 1
