# Unknown key inside a UAV, with did-you-mean; the real key is then missing.
# expect-count: 2
# expect: uavs[0].positon: unknown key (did you mean 'position'?)
# expect-line: 9
# expect: uavs[0].position: required key missing (the start position [x, y, z] in m)
# expect-line: 9
name: uav_key_typo
uavs:
  - positon: [0, 0, 10]
    target: [50, 0, 10]
