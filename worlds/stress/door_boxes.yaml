# Stress (worlds/stress/README.md): a 0.81 m door in a wall across a room, reached from a start
# drawn in a wide region, with 3-6 boxes drawn anew for every run on both sides of the wall and
# beside the route (0.35 m off it), so that the chair turns near faces it has not looked at.
name: door_boxes
arena: {width: 8, height: 9}
doors:
  - name: door
    from: [0, 4.5]
    to: [8, 4.5]
    at: [4.0, 4.5]
    width: 0.81
random_boxes:
  count: [3, 6]
  size: [0.3, 0.7]
  angle: [0, 1.5708]
  region: [[0.5, 1.5], [7.5, 7.5]]
  clearance_start: 0.8
  clearance_route: 0.35
  spacing: 0.6
start:
  region: [[1.0, 0.8], [7.0, 1.4]]
  heading: [0.6, 2.5]
route: [[4.0, 1.1], [4.0, 3.2], [4.0, 5.6], [6.5, 7.5]]
goal:
  region: [[5.8, 7.0], [8.0, 9.0]]
eval:
  time_limit: 60
  door_sweep: false
  driver: {drift_omega: 0.15, corner_cut: 0.6}
