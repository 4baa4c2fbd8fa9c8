# Validation (worlds/val/README.md): north through a room, then right through a door (x = 4)
# into a 0.95 m hallway (y in [3.325, 4.275]) that runs on 1 m past the goal.
name: door_into_hallway_right
arena: {width: 9, height: 6}
walls:
  - {center: [6.525, 1.6625], size: [4.95, 3.325], angle: 0}   # below the hallway
  - {center: [6.525, 5.1375], size: [4.95, 1.725], angle: 0}   # above the hallway
doors:
  - name: door
    from: [4, 0]
    to: [4, 6]
    at: [4, 3.8]
    width: 0.81
start:
  pose: [2.0, 0.8, 1.5707963267948966]
route: [[2.0, 0.8], [2.0, 3.8], [7.6, 3.8]]
goal:
  region: [[7.0, 3.325], [8.0, 4.275]]
eval:
  time_limit: 40
