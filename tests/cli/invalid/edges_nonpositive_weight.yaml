# A listed link needs a weight a_ij > 0; zero and negative weights are errors, both reported.
# expect-count: 2
# expect: graph.edges[0][2]: weights must be finite and > 0, got 0
# expect-line: 20
# expect: graph.edges[1][2]: weights must be finite and > 0, got -1.5
# expect-line: 21
name: edges_nonpositive_weight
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
  edges:
    - [1, 2, 0]
    - [2, 3, -1.5]
