# Validation (worlds/val/README.md): north along a 0.95 m hallway (x in [1.525, 2.475]), through a
# door at its end (y = 4), then right in the room beyond.
name: door_hallway_right
arena: {width: 6, height: 8}
walls:
  - {center: [0.7625, 2.0], size: [1.525, 4.0], angle: 0}   # left of the hallway
  - {center: [4.2375, 2.0], size: [3.525, 4.0], angle: 0}   # right of the hallway
doors:
  - name: door
    from: [0, 4]
    to: [6, 4]
    at: [2, 4]
    width: 0.81
start:
  pose: [2.0, 0.8, 1.5707963267948966]
route: [[2.0, 0.8], [2.0, 4.0], [2.0, 5.6], [5.2, 5.6]]
goal:
  region: [[4.4, 4.6], [6.0, 6.6]]
eval:
  time_limit: 40
