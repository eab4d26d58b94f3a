# A negative damping weight k_v.
# expect: controller.velocity_damping: must be finite and >= 0, got -0.5
# expect-line: 6
name: negative_velocity_damping
controller:
  velocity_damping: -0.5
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
