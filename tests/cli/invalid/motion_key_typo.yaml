# Unknown key in an obstacle's motion map, with did-you-mean; the real key is then missing.
# expect-count: 2
# expect: obstacles[0].motion.speed: required key missing (in m/s, > 0)
# expect-line: 15
# expect: obstacles[0].motion.sped: unknown key (did you mean 'speed'?)
# expect-line: 15
name: motion_key_typo
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - type: sphere
    position: [25, 20, 10]
    radius: 2
    motion: {to: [25, -20, 10], sped: 1}
