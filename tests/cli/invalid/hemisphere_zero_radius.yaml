# An obstacle radius of 0.
# expect: obstacles[0].radius: must be finite and > 0, got 0
# expect-line: 11
name: hemisphere_zero_radius
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - type: hemisphere
    position: [25, 20, 0]
    radius: 0
# expect-count: 1
