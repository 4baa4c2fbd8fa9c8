# corridor_oncoming_yield.yaml with the people blind to the chair (reacts: ignore): only the chair can avoid
# a contact, as in CrowdNav's setting. The scenario is described there.
name: corridor_oncoming_ignore
arena: {width: 14, height: 1.8}
people:
  - {route: [[13.3, 0.9], [0.6, 0.9]], route_jitter: 0.2, start_jitter: 1.0, reacts: ignore}
start:
  pose: [1.0, 0.9, 0]
route: [[1.0, 0.9], [13.0, 0.9]]
goal:
  region: [[11.8, 0], [13.2, 1.8]]
eval:
  time_limit: 40
