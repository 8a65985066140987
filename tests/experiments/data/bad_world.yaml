# A world file with an invalid value on line 5 (tests/experiments: world-stats error message).
world:
  name: bad
  bounds: {min: [-10, -10], max: [10, 10]}
  terrain: {type: rough, amplitude: -1}
trajectory:
  waypoints: [[0, 0], [5, 0]]
