# People, scenario 6: a busy lobby, 14 m x 12 m, that the user crosses from A (left) to B
# (right): one flow of people between the bottom and the top (up to 8 at once, 6 under way at the
# start), one between the top-left and the bottom-right corners (up to 6, 4 at the start), and a
# pair standing and talking beside the way: 10-16 people at a time.
name: lobby_yield
arena: {width: 14, height: 12}
people:
  - {route: [[7.0, 7.2]], radius: 0.25, reacts: yield}
  - {route: [[7.6, 7.4]], radius: 0.25, reacts: yield}
flows:
  - {from: [[2.5, 0.5], [11.5, 1.5]], to: [[2.5, 10.5], [11.5, 11.5]], rate: 0.6, max: 8,
     initial: 6, reacts: yield}
  - {from: [[0.5, 9.0], [3.0, 11.5]], to: [[11.0, 0.5], [13.5, 3.0]], rate: 0.4, max: 6,
     initial: 4, reacts: yield}
start:
  pose: [1.2, 6.0, 0]
route: [[1.2, 6.0], [12.6, 6.0]]
goal:
  region: [[11.8, 5.0], [13.2, 7.0]]
eval:
  time_limit: 60
