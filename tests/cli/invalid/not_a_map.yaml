# expect: error: a scenario file is a map of keys (name, time, uavs, graph, obstacles, ...), got a list of 1 item
# expect-line: 3
- position: [0, 0, 10]
  target: [50, 0, 10]
# expect-count: 1
