# Stress (worlds/stress/README.md): from a room with 2-5 boxes drawn anew for every run, a right
# turn through a 0.81 m door into a 1.6 m hallway, with a second door at its end; the driver cuts
# corners more than the evaluation's. Hallway: x in [0, 6], y in [5.5, 7.1], doors at x = 2 (from
# the room below) and at x = 6 (its end).
name: hallway_door_boxes
arena: {width: 9, height: 8}
walls:
  - {center: [3.0, 7.55], size: [6.0, 0.9], angle: 0}      # above the hallway
doors:
  - name: door
    from: [0, 5.45]
    to: [6.0, 5.45]
    at: [2.0, 5.45]
    width: 0.81
  - name: end
    from: [6.05, 5.4]
    to: [6.05, 8.0]
    at: [6.05, 6.3]
    width: 0.81
random_boxes:
  count: [2, 5]
  size: [0.3, 0.7]
  angle: [0, 1.5708]
  region: [[0.5, 0.5], [8.5, 4.8]]
  clearance_start: 0.8
  clearance_route: 0.4
  spacing: 0.6
start:
  region: [[5.5, 1.0], [7.5, 2.0]]
  heading: [2.0, 3.0]
route: [[6.5, 1.5], [2.0, 3.0], [2.0, 6.3], [6.0, 6.3], [8.0, 6.3]]
goal:
  region: [[7.0, 5.0], [9.0, 7.5]]
eval:
  time_limit: 80
  door_sweep: false
  driver: {corner_cut: 0.6, drift_omega: 0.12}
