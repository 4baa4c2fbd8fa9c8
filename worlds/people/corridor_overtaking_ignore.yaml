# corridor_overtaking_yield.yaml with the people blind to the chair (reacts: ignore): only the chair can avoid
# a contact, as in CrowdNav's setting. The scenario is described there.
name: corridor_overtaking_ignore
arena: {width: 14, height: 1.8}
people:
  - {route: [[0.4, 0.9], [13.6, 0.9]], speed: [1.2, 1.6], route_jitter: 0.2, start_time: 0.5,
     start_jitter: 2.0, reacts: ignore}
start:
  pose: [2.2, 0.9, 0]
route: [[2.2, 0.9], [13.0, 0.9]]
goal:
  region: [[11.8, 0], [13.2, 1.8]]
eval:
  time_limit: 40
