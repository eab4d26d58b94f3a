# graph.edges must be a list of links.
# expect: graph.edges: expected a list of links [i, j, a_ij] (UAV i receives from UAV j, ids 1 to 2), got
# expect-line: 13
name: edges_not_a_list
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  edges: {1: 2}
# expect-count: 1
