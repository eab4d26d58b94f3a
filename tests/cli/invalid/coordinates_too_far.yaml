# At x = 1e17 m a double's spacing is 16 m: a UAV at 10 m/s never moved, unflagged (issue 13,
# item 8). Coordinates are limited to +-1e7 m (beyond any local frame).
# expect: uavs[0].position: every coordinate must be within +-10000000 (validation.hpp, kMaxCoordinate), got 1e+17
# expect-line: 7
name: coordinates_too_far
uavs:
  - position: [1e17, 0, 10]
    target: [1e7, 0, 10]
# expect-count: 1
