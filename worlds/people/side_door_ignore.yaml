# side_door_yield.yaml with the people blind to the chair (reacts: ignore): only the chair can avoid
# a contact, as in CrowdNav's setting. The scenario is described there.
name: side_door_ignore
arena: {width: 14, height: 5}
walls:
  - {from: [0, 1.85], to: [6.05, 1.85]}
  - {from: [6.95, 1.85], to: [14, 1.85]}
people:
  - {route: [[6.5, 3.6], [6.5, 1.3], [5.5, 0.6], [0.6, 0.6]], route_jitter: 0.1,
     start_time: 4.0, start_jitter: 4.0, reacts: ignore}
start:
  pose: [1.0, 0.9, 0]
route: [[1.0, 0.9], [13.0, 0.9]]
goal:
  region: [[11.8, 0], [13.2, 1.8]]
eval:
  time_limit: 40
