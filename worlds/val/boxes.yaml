# Validation (worlds/val/README.md): an open room, a route with three turns, two boxes on it,
# two 0.3 m beside it, two away from it.
name: boxes
arena: {width: 9, height: 9}
boxes:
  - {center: [1.0, 3.0], size: [0.5, 0.5], angle: 0.3}     # on the first leg
  - {center: [2.95, 5.71], size: [0.5, 0.5], angle: 0}     # 0.3 m right of the second leg
  - {center: [6.27, 5.73], size: [0.5, 0.5], angle: 0.2}   # on the third leg
  - {center: [8.55, 2.6], size: [0.5, 0.6], angle: 0}      # 0.3 m right of the last leg
  - {center: [4.5, 3.0], size: [1.2, 1.0], angle: 0.4}     # away from the route
  - {center: [2.5, 8.2], size: [0.8, 0.6], angle: 0}       # away from the route
start:
  pose: [1.0, 0.9, 1.5707963267948966]
route: [[1.0, 0.9], [1.0, 5.0], [4.5, 7.5], [8.0, 4.0], [8.0, 1.2]]
goal:
  center: [8.0, 1.2]
  radius: 0.6
eval:
  time_limit: 60
