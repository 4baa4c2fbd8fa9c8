# People, scenario 1: a corridor 1.8 m wide and 14 m long; a person walks the other way down its
# middle toward the chair (route jittered 0.2 m, start within 1 s). Together they fill 1.2 of
# the 1.8 m: one of them has to keep to a side. `reacts: yield`: the person steers around the
# chair; the _ignore twin has the same person blind to it.
name: corridor_oncoming_yield
arena: {width: 14, height: 1.8}
people:
  - {route: [[13.3, 0.9], [0.6, 0.9]], route_jitter: 0.2, start_jitter: 1.0, reacts: yield}
start:
  pose: [1.0, 0.9, 0]
route: [[1.0, 0.9], [13.0, 0.9]]
goal:
  region: [[11.8, 0], [13.2, 1.8]]
eval:
  time_limit: 40
