# expect: controller.unlinked.weight: must be finite and >= 0, got -1
# expect-line: 5
name: negative_unlinked_weight
controller:
  unlinked: {weight: -1, distance: 10}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
