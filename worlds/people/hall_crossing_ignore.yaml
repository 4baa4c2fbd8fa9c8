# hall_crossing_yield.yaml with the people blind to the chair (reacts: ignore): only the chair can avoid
# a contact, as in CrowdNav's setting. The scenario is described there.
name: hall_crossing_ignore
arena: {width: 12, height: 10}
people:
  - {route: [[4.0, 1.0], [4.2, 9.0]], route_jitter: 0.4, start_time: 1.0, start_jitter: 3.0,
     reacts: ignore}
  - {route: [[6.5, 9.0], [6.3, 1.0]], route_jitter: 0.4, start_time: 4.0, start_jitter: 4.0,
     reacts: ignore}
  - {route: [[8.5, 1.0], [8.7, 9.0]], route_jitter: 0.4, start_time: 8.0, start_jitter: 4.0,
     reacts: ignore}
start:
  pose: [1.2, 5.0, 0]
route: [[1.2, 5.0], [11.0, 5.0]]
goal:
  region: [[10.0, 4.0], [11.4, 6.0]]
eval:
  time_limit: 40
