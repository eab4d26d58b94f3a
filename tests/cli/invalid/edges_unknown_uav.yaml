# graph.edges names a UAV id that is not in uavs (ids are 1-based).
# expect: graph.edges[3][1]: UAV id 12 does not exist (4 UAVs)
# expect-line: 23
name: edges_unknown_uav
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
  - position: [0, 30, 10]
    target: [50, 30, 10]
    offset: [0, 30, 0]
graph:
  edges:
    - [1, 2, 1]
    - [2, 3, 1]
    - [3, 4, 1]
    - [4, 12, 1]
# expect-count: 1
