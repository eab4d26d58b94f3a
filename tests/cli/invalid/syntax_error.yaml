# expect: YAML syntax error: end of sequence flow not found
# expect-line: 6
name: syntax_error
uavs:
  - position: [0, 0, 10
    target: [50, 0, 10]
graph: {adjacency: [[0]]}
# expect-count: 1
