# scales.exponent_cap outside (0, 60] (e^cap must stay finite in float).
# expect: controller.scales.exponent_cap: must be in (0, 60], got 100
# expect-line: 6
name: exponent_cap_too_large
controller:
  scales: {exponent_cap: 100}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
