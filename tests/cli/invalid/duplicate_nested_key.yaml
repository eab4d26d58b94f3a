# A duplicate key inside a list item (yaml-cpp keeps the last; the loader reports it).
# expect: uavs[0].position: duplicate key (first given at line 6)
# expect-line: 8
name: duplicate_nested_key
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    position: [1, 0, 10]
# expect-count: 1
