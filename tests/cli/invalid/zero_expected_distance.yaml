# expect: uavs[0].offset: linked UAVs 2 and 1 need an expected distance d_uij > 0, got 0
# expect-line: 7
name: zero_expected_distance
formation: {target: [50, 0, 10]}
uavs:
  - position: [0, 0, 10]
    offset: [0, 0, 0]
  - position: [0, 10, 10]
    offset: [0, 0, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
# The one undirected link 1-2 is reported once per direction (a_12 and a_21), on each UAV's
# offset: two errors for one zero distance. Questionable (one would do); pinned as it is.
# expect: uavs[1].offset: linked UAVs 1 and 2 need an expected distance d_uij > 0, got 0
# expect-line: 9
# expect-count: 2
