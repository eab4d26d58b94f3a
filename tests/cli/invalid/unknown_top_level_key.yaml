# expect: obstacle: unknown key (did you mean 'obstacles'?)
# expect-line: 6
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacle:
  - {type: sphere, position: [25, 0, 10], radius: 2}
# expect-count: 1
