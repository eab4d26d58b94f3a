# A UAV id must be an integer.
# expect: graph.edges[0][0]: expected a UAV id (an integer from 1 to 2), got 1.5
# expect-line: 14
name: edges_non_integer_id
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 10, 0]
graph:
  edges:
    - [1.5, 2, 1]
# expect-count: 1
