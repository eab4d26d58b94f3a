# .inf where a finite number is needed.
# expect: dynamics.max_speed: must be finite and > 0, got inf
# expect-line: 5
name: inf_max_speed
dynamics: {max_speed: .inf}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
