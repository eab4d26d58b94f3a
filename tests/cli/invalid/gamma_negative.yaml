# gamma_3 <= 0 (negative).
# expect: controller.gains.gamma3: must be finite and > 0, got -1
# expect-line: 6
name: gamma_negative
controller:
  gains: {gamma3: -1}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
