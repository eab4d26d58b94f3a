# gamma_2 <= 0 (zero).
# expect: controller.gains.gamma2: must be finite and > 0, got 0
# expect-line: 8
name: gamma_zero
controller:
  gains:
    gamma1: 0.5
    gamma2: 0
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
