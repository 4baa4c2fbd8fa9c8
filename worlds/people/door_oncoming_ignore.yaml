# door_oncoming_yield.yaml with the people blind to the chair (reacts: ignore): only the chair can avoid
# a contact, as in CrowdNav's setting. The scenario is described there.
name: door_oncoming_ignore
arena: {width: 10, height: 6}
doors:
  - name: door
    from: [5, 0]
    to: [5, 6]
    at: [5, 3]
    width: 0.81
people:
  - {route: [[8.6, 3.0], [5.0, 3.0], [1.2, 3.6]], route_jitter: 0.15, start_time: 1.0,
     start_jitter: 3.0, reacts: ignore}
start:
  pose: [1.2, 3.0, 0]
route: [[1.2, 3.0], [5.0, 3.0], [8.5, 3.0]]
goal:
  region: [[7.8, 2.2], [9.2, 3.8]]
eval:
  time_limit: 50
  door_sweep: false
