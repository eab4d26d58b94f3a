# A line starting with ',' outside any flow collection. yaml-cpp 0.7's LoadAll loops forever on
# this (allocating without bound); the loader must report it instead of hanging.
# expect: YAML syntax error: unexpected ','
# expect-line: 5
, name: top_level_comma
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
