# Experiment 1, test 3 (paper Fig. 8c): corridors with turns, as in a house. Five 1.8 m wide
# corridors joined by four 90 degree turns (an S), from A (bottom left) to B (top right). 1.8 m is
# narrow for VFH+, whose obstacles are enlarged by robot radius + safety distance = 0.71 m (Table
# A2): it leaves 0.38 m of free width. The free space is the arena minus four blocks:
#   bottom   y in [0, 1.8],   x in [0, 6.6]    right   x in [4.8, 6.6], y in [0, 5.1]
#   middle   y in [3.3, 5.1], x in [1.5, 6.6]  left    x in [1.5, 3.3], y in [3.3, 8.4]
#   top      y in [6.6, 8.4], x in [1.5, 9.5]
# The goal region (the top corridor's x in [7.4, 8.5], around B) ends 1 m before the corridor's
# end wall. With the wall at its edge (x = 8.5, as first written), entering it meant driving the
# chair's front (0.55 m ahead of the pose) to within 0.55 m of a dead end, and a controller that
# keeps more distance from a wall ahead failed a run it had driven to B.
name: corridor
arena: {width: 9.5, height: 8.4}
walls:
  - {center: [2.4, 2.55], size: [4.8, 1.5], angle: 0}
  - {center: [8.05, 3.3], size: [2.9, 6.6], angle: 0}
  - {center: [0.75, 5.85], size: [1.5, 5.1], angle: 0}
  - {center: [4.95, 5.85], size: [3.3, 1.5], angle: 0}
start:
  pose: [0.9, 0.9, 0]
route: [[0.9, 0.9], [5.7, 0.9], [5.7, 4.2], [2.4, 4.2], [2.4, 7.5], [8.0, 7.5]]
goal:
  region: [[7.4, 6.6], [8.5, 8.4]]
eval:
  time_limit: 80
