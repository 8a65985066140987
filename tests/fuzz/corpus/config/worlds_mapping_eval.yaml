# Mapping evaluation of the paper (Sec. V-B, Figs. 3 and 4): the robot travels 6 m along a
# straight line with texture-rich grass on its left (y > 0) and textureless ground on its right
# (y < 0). Flat terrain. Keys: docs/simulation.md.
world:
  name: mapping_eval
  seed: 3
  bounds: {min: [-15, -15], max: [21, 15]}
  background: textureless
  surfaces:
    grass: {density: 20.0, texture: [0.5, 1.0]}
    textureless: {density: 0.3, texture: [0.05, 0.3]}
  terrain: {type: flat}
  regions:
    - {name: grass_left, surface: grass, priority: 1,
       polygon: [[-15, 0], [21, 0], [21, 15], [-15, 15]]}
trajectory:
  closed: false
  waypoints:
    - [0, 0]
    - [6, 0]
