# Negative adjacency weights, both entries reported.
# expect-count: 2
# expect: graph.adjacency[0][1]: weights must be finite and >= 0, got -1
# expect-line: 17
# expect: graph.adjacency[1][0]: weights must be finite and >= 0, got -1
# expect-line: 18
name: negative_adjacency_weight
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
graph:
  adjacency:
    - [0, -1]
    - [-1, 0]
