# An override that creates an unknown top-level key was blamed on FILE:1:1 (issue 13, item 10):
# the override is the source, so it is named.
# args: --set nonsense.deep=2
# expect: --set nonsense.deep=2: error: nonsense: unknown key
name: override_creates_unknown
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
