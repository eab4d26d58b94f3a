# A moving obstacle with speed 0.
# expect: obstacles[0].motion.speed: must be finite and > 0, got 0
# expect-line: 12
name: moving_speed_zero
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - type: sphere
    position: [25, 20, 10]
    radius: 2
    motion: {to: [25, -20, 10], speed: 0}
# expect-count: 1
