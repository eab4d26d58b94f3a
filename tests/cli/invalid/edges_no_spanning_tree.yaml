# Directed links 2 <- 1 and 2 <- 3: UAVs 1 and 3 receive from nobody, so no UAV reaches all.
# expect: graph.edges: the graph has no spanning tree (assumption 3)
# expect-line: 17
name: edges_no_spanning_tree
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
  - position: [0, 20, 10]
    target: [50, 20, 10]
    offset: [0, 20, 0]
graph:
  undirected: false
  edges:
    - [2, 1, 1]
    - [2, 3, 1]
# expect-count: 1
