# A UAV without target and no formation.target.
# expect: uavs[0].target: required key missing (the target [x, y, z] in m, or give formation.target and an offset)
# expect-line: 6
name: missing_target
uavs:
  - position: [0, 0, 10]
# expect-count: 1
