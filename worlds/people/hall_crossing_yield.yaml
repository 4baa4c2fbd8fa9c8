# People, scenario 3: an open hall 12 m x 10 m the user drives across from A (left) to B
# (right), while three people cross the chair's path from below and from above, starting at
# times drawn so that each meets the chair at a different distance in every run.
name: hall_crossing_yield
arena: {width: 12, height: 10}
people:
  - {route: [[4.0, 1.0], [4.2, 9.0]], route_jitter: 0.4, start_time: 1.0, start_jitter: 3.0,
     reacts: yield}
  - {route: [[6.5, 9.0], [6.3, 1.0]], route_jitter: 0.4, start_time: 4.0, start_jitter: 4.0,
     reacts: yield}
  - {route: [[8.5, 1.0], [8.7, 9.0]], route_jitter: 0.4, start_time: 8.0, start_jitter: 4.0,
     reacts: yield}
start:
  pose: [1.2, 5.0, 0]
route: [[1.2, 5.0], [11.0, 5.0]]
goal:
  region: [[10.0, 4.0], [11.4, 6.0]]
eval:
  time_limit: 40
