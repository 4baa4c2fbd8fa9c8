# Validation (worlds/val/README.md): a 1.7 m corridor east, a left turn north, a right turn east;
# it runs on 0.8 m past the goal.
name: corridor_zigzag
arena: {width: 11, height: 7}
walls:
  - {center: [2.575, 4.35], size: [5.15, 5.3], angle: 0}   # inside the first turn
  - {center: [8.925, 2.3], size: [4.15, 4.6], angle: 0}    # inside the second turn
  - {center: [8.075, 6.65], size: [5.85, 0.7], angle: 0}   # above the last leg
start:
  pose: [0.9, 0.85, 0]
route: [[0.9, 0.85], [6.0, 0.85], [6.0, 5.45], [10.0, 5.45]]
goal:
  region: [[9.0, 4.6], [10.2, 6.3]]
eval:
  time_limit: 50
