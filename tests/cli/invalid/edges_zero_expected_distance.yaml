# A link's own expected distance (4th element) must be > 0.
# expect: graph.edges[0][3]: linked UAVs 1 and 2 need an expected distance d_uij > 0, got 0
# expect-line: 14
name: edges_zero_expected_distance
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  edges:
    - [1, 2, 1, 0]
# expect-count: 1
