# Two or three boxes drawn anew for every run across the driver's straight route: unassisted
# driving hits one in some runs and not in others. Used by the eval tests of random boxes
# (recorded per run, pictured per run).
name: boxes_ahead
arena: {width: 8, height: 4}
random_boxes:
  count: [2, 3]
  size: [0.3, 0.5]
  angle: [0, 1.5708]
  region: [[2.5, 0.5], [6.5, 3.5]]
  clearance_start: 1.0
  clearance_route: 0.0
start:
  pose: [1.0, 2.0, 0]
route: [[1.0, 2.0], [7.5, 2.0]]
goal:
  region: [[7.0, 0], [8, 4]]
eval:
  time_limit: 20
  door_sweep: false
  driver: {tremor_v: 0, tremor_omega: 0, drift_omega: 0}
