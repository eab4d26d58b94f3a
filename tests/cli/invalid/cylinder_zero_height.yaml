# A cylinder needs height > 0.
# expect: obstacles[0].height: must be finite and > 0, got 0
# expect-line: 9
name: cylinder_zero_height
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: cylinder, position: [25, 20, 0], radius: 2, height: 0}
# expect-count: 1
