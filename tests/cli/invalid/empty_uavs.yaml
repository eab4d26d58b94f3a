# uavs: with no entries.
# expect: uavs: needs at least one UAV
# expect-line: 5
name: empty_uavs
uavs:
# expect-count: 1
