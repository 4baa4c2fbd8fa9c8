# lobby_yield.yaml with the people blind to the chair (reacts: ignore): only the chair can avoid
# a contact, as in CrowdNav's setting. The scenario is described there.
name: lobby_ignore
arena: {width: 14, height: 12}
people:
  - {route: [[7.0, 7.2]], radius: 0.25, reacts: ignore}
  - {route: [[7.6, 7.4]], radius: 0.25, reacts: ignore}
flows:
  - {from: [[2.5, 0.5], [11.5, 1.5]], to: [[2.5, 10.5], [11.5, 11.5]], rate: 0.6, max: 8,
     initial: 6, reacts: ignore}
  - {from: [[0.5, 9.0], [3.0, 11.5]], to: [[11.0, 0.5], [13.5, 3.0]], rate: 0.4, max: 6,
     initial: 4, reacts: ignore}
start:
  pose: [1.2, 6.0, 0]
route: [[1.2, 6.0], [12.6, 6.0]]
goal:
  region: [[11.8, 5.0], [13.2, 7.0]]
eval:
  time_limit: 60
