# A valid file made invalid by a command-line override: the override is named as the source.
# args: --set controller.scales.length_unit=-1
# expect: --set controller.scales.length_unit=-1: error: controller.scales.length_unit: must be finite and > 0, got -1
name: override_out_of_range
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
