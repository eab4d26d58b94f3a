# An undirected link listed twice, the second time the other way round.
# expect: graph.edges[2]: duplicate edge: UAVs 2 and 1 are already linked by graph.edges[0] (graph.undirected: list each link once)
# expect-line: 20
name: edges_duplicate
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
  undirected: true
  edges:
    - [1, 2, 1]
    - [2, 3, 1]
    - [2, 1, 1]
# expect-count: 1
