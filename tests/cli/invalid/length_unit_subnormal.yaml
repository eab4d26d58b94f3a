# A length unit of 5e-324 (the smallest double) makes 1 / length_unit infinite (issue 13, item 8).
# expect: controller.scales.length_unit: must be in [1e-09, 1e+09] (the range the controller computes with; validation.hpp), got 4.94065646e-324
# expect-line: 6
name: length_unit_subnormal
controller:
  scales: {length_unit: 5e-324}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
