# expect: obstacles[0].motion.speed: required key missing
# expect-line: 11
name: moving_without_speed
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - type: sphere
    position: [25, 20, 10]
    radius: 2
    motion: {to: [25, -20, 10]}
# expect-count: 1
