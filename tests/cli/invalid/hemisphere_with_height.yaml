# expect: obstacles[0].height: only a cylinder has a height (this obstacle is a hemisphere)
# expect-line: 8
name: hemisphere_with_height
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: hemisphere, position: [25, 20, 0], radius: 2, height: 4}
# expect-count: 1
