# An empty list of links for two UAVs.
# expect: graph.edges: the graph has no spanning tree (assumption 3): the list of links is empty
# expect-line: 13
name: edges_empty
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  edges: []
# expect-count: 1
