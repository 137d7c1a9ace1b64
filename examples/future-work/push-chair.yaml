# "Push this chair 10 cm away" (the thesis, Chapter 5): a number parameter
# generalized to a target and the range the teacher showed.
name: Push this chair 10 cm away
behaviors:
  Grasp: {name: Grasp the chair, parameters: {chair: {object: {kind: chair}}}}
  Push:  {name: Push, parameters: {chair: {object: {kind: chair}}, distance: {number: cm}}}
  Release: {name: Let go}
objects:
  chair_1: {kind: chair}
  chair_2: {kind: chair}
demonstrations:
  - Grasp(chair=chair_1) Push(chair=chair_1, distance=9) Release
  - Grasp(chair=chair_1) Push(chair=chair_1, distance=11) Release
  - Grasp(chair=chair_1) Push(chair=chair_1, distance=10) Release
