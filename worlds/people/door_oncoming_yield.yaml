# People, scenario 5: two rooms joined by the 0.81 m door (ADA's narrowest), the chair driving
# from the left room to the right one while a person comes through the door the other way. Only
# one of them fits the doorway at a time. No door sweep here: the door stays 0.81 m.
name: door_oncoming_yield
arena: {width: 10, height: 6}
doors:
  - name: door
    from: [5, 0]
    to: [5, 6]
    at: [5, 3]
    width: 0.81
people:
  - {route: [[8.6, 3.0], [5.0, 3.0], [1.2, 3.6]], route_jitter: 0.15, start_time: 1.0,
     start_jitter: 3.0, reacts: yield}
start:
  pose: [1.2, 3.0, 0]
route: [[1.2, 3.0], [5.0, 3.0], [8.5, 3.0]]
goal:
  region: [[7.8, 2.2], [9.2, 3.8]]
eval:
  time_limit: 50
  door_sweep: false
