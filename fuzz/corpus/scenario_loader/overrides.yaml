#set controller.repulsive.q=1.5
#set obstacles[0].radius=.nan
uavs:
  - {position: [0, 0, 10], target: [50, 0, 10]}
obstacles:
  - {type: cylinder, position: [25, 0, 0], radius: 2, height: 8, motion: {to: [25, 9, 0], speed: 1}}
