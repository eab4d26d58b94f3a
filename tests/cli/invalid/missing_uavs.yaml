# Required top-level key uavs missing.
# expect: uavs: required key missing (the list of UAVs, each with position and target)
# expect-line: 4
name: missing_uavs
time: {dt: 0.05, duration: 10}
# expect-count: 1
