# max_speed 1e308 passed validation and gave a zero command every step (issue 13, item 8). The
# window rejects it; the tunnelling check (max_speed dt < d_min) would not, being a product.
# expect: dynamics.max_speed: must be in [1e-09, 1e+09] (the range the controller computes with; validation.hpp), got 1e+308
# expect-line: 6
name: max_speed_huge
dynamics: {max_speed: 1e308}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
