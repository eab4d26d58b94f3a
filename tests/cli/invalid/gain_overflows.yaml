# A gain that passes "finite and > 0" but overflows every product of Eq. 27 (issue 13, item 8):
# 1.7e308 made every command zero. Parameters must lie in the window the controller computes with.
# expect: controller.gains.gamma3: must be in [1e-09, 1e+09] (the range the controller computes with; validation.hpp), got 1.7e+308
# expect-line: 7
name: gain_overflows
controller:
  gains: {gamma3: 1.7e308}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
