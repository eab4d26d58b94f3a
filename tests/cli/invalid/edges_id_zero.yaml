# graph.edges ids start at 1, as in the paper: 0 is no UAV.
# expect: graph.edges[0][0]: UAV id 0 does not exist (2 UAVs)
# expect-line: 13
name: edges_id_zero
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  edges: [[0, 1, 2.0]]
# expect-count: 1
