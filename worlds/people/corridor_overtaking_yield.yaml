# People, scenario 2: the 1.8 m corridor, a person overtaking the chair from behind at a brisk
# walk (1.2-1.6 m/s), starting 0-2 s after the chair. The LiDAR sees 90 degrees either side of
# ahead only: the person is invisible until they draw level. `reacts: yield`: they pass beside
# the chair; the _ignore twin walks into its back (a person-caused contact, then squeezes by).
name: corridor_overtaking_yield
arena: {width: 14, height: 1.8}
people:
  - {route: [[0.4, 0.9], [13.6, 0.9]], speed: [1.2, 1.6], route_jitter: 0.2, start_time: 0.5,
     start_jitter: 2.0, reacts: yield}
start:
  pose: [2.2, 0.9, 0]
route: [[2.2, 0.9], [13.0, 0.9]]
goal:
  region: [[11.8, 0], [13.2, 1.8]]
eval:
  time_limit: 40
