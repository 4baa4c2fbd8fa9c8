# Experiment 2, test 3 (paper Fig. 9c): from a room, head for a door, turning, and enter the
# 0.91 m hallway behind it. The room is x in [0, 3.95]; the door (default 0.81 m) is in the wall
# x = 4; the hallway is y in [1.545, 2.455], x in [4.05, 9], and B (x = 7.6) is 3.6 m in. The
# goal region (x in [7, 8]) ends 1 m before the hallway's end wall: with the wall at its edge
# (x = 8, as first written), entering it meant driving the chair's front to within 0.45 m of a
# dead end.
name: door_into_corridor
arena: {width: 9, height: 6}
walls:
  - {center: [6.525, 0.7725], size: [4.95, 1.545], angle: 0}   # below the hallway
  - {center: [6.525, 4.2275], size: [4.95, 3.545], angle: 0}   # above the hallway
doors:
  - name: door
    from: [4, 0]
    to: [4, 6]
    at: [4, 2]
    width: 0.81
start:
  pose: [2.0, 5.2, -1.5707963267948966]
route: [[2.0, 5.2], [2.0, 2.0], [7.6, 2.0]]
goal:
  region: [[7.0, 1.545], [8.0, 2.455]]
eval:
  time_limit: 40
