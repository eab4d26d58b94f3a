# Wrong type: uavs given a map instead of a list.
# expect: uavs: expected a list of UAVs (each a map with position and target), got a map
# expect-line: 5
name: uavs_not_a_list
uavs:
  position: [0, 0, 10]
  target: [50, 0, 10]
# expect-count: 1
