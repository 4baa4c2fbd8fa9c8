# People, scenario 4: the 1.8 m corridor (y in [0, 1.8]) with a side room above it behind a wall
# (y = 1.8 to 1.9) with a 0.9 m doorway at x = 6.5. A person waits in the room out of the LiDAR's
# sight, then steps out through the doorway into the corridor, across the chair's path, and walks
# on toward where the chair came from; their start is drawn so that they appear 0-4 m ahead.
name: side_door_yield
arena: {width: 14, height: 5}
walls:
  - {from: [0, 1.85], to: [6.05, 1.85]}
  - {from: [6.95, 1.85], to: [14, 1.85]}
people:
  - {route: [[6.5, 3.6], [6.5, 1.3], [5.5, 0.6], [0.6, 0.6]], route_jitter: 0.1,
     start_time: 4.0, start_jitter: 4.0, reacts: yield}
start:
  pose: [1.0, 0.9, 0]
route: [[1.0, 0.9], [13.0, 0.9]]
goal:
  region: [[11.8, 0], [13.2, 1.8]]
eval:
  time_limit: 40
