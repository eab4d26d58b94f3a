# v_max <= 0.
# expect: dynamics.max_speed: must be finite and > 0, got 0
# expect-line: 6
name: max_speed_zero
dynamics:
  max_speed: 0
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
