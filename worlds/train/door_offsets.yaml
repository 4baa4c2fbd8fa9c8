# A training world for crossing a door from open space when the user does not aim at its
# centre: a 0.83 m door in a wall across a room and a pilot route straight through the wall at
# x = 4. By default the route crosses the door's centre; a mixture entry moves the door sideways
# (doors.0.at=[X, 5]) so that following the joystick exactly clips a jamb and the chair (0.7 m
# wide, 6.5 cm a side) has to correct by a few centimetres. Starts are drawn 3-4 m before the
# wall, facing it within 20 degrees; a few boxes away from the route.
name: door_offsets
arena: {width: 8, height: 10, boundary_walls: true, wall_thickness: 0.15}
doors:
  - name: door
    from: [0.0, 5.0]
    to: [8.0, 5.0]
    at: [4.0, 5.0]
    width: 0.83
    thickness: 0.15
random_boxes:
  count: [0, 2]
  size: [0.3, 0.6]
  angle: [0, 1.5708]
  region: [[0.3, 0.3], [7.7, 9.7]]
  clearance_start: 1.0
  clearance_route: 0.8
  spacing: 0.1
start:
  region: [[3.2, 1.0], [4.8, 2.0]]
  heading: [1.22, 1.92]
route: [[4.0, 1.5], [4.0, 8.5]]
goal: {center: [4.0, 8.5], radius: 0.5}
