# Validation (worlds/val/README.md): a door in a wall across a room, reached on a diagonal that
# straightens 1.5 m before the wall, so the chair arrives turning and off-centre.
name: door_diagonal
arena: {width: 7, height: 8}
doors:
  - name: door
    from: [0, 4.5]
    to: [7, 4.5]
    at: [4.2, 4.5]
    width: 0.81
start:
  pose: [2.6, 1.2, 0.85]
route: [[2.6, 1.2], [4.2, 3.0], [4.2, 7.2]]
goal:
  region: [[0, 6.3], [7, 8]]
eval:
  time_limit: 40
