# Stress (worlds/stress/README.md): a 1.8 m corridor with a left and a right turn, 4-8 small boxes
# drawn anew for every run against its walls and into its middle, so that the way narrows to less
# than the chair's width in some runs; a driver that drifts more than the evaluation's.
# Corridor: x in [0, 6], y in [0.5, 2.3]; then x in [4.2, 6], y up to 7; then y in [5.2, 7],
# x up to 10.
name: box_corridor
arena: {width: 10, height: 8}
walls:
  - {center: [2.1, 4.65], size: [4.2, 4.7], angle: 0}     # inside of the first turn
  - {center: [8.0, 2.6], size: [4.0, 5.2], angle: 0}      # below the last leg
  - {center: [3.0, 0.25], size: [6.0, 0.5], angle: 0}     # below the first leg
  - {center: [5.0, 7.5], size: [10.0, 1.0], angle: 0}     # above the last leg
random_boxes:
  count: [4, 8]
  size: [0.2, 0.45]
  angle: [0, 1.5708]
  region: [[1.8, 0.5], [9.5, 7.0]]
  clearance_start: 0.8
  clearance_route: 0.3
  spacing: 0.15
start:
  region: [[0.7, 1.2], [1.0, 1.6]]
  heading: [-0.3, 0.3]
route: [[0.8, 1.4], [5.1, 1.4], [5.1, 6.1], [9.5, 6.1]]
goal:
  region: [[9.0, 5.2], [10.0, 7.0]]
eval:
  time_limit: 90
  door_sweep: false
  driver: {drift_omega: 0.15, tremor_omega: 0.08}
