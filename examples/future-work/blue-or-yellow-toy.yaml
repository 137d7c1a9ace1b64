# "Clean up the blue or yellow toy" (the thesis, Chapter 5: generalizing a
# task's parameters). Three demonstrations: the blue toy twice, the yellow
# toy once; the red toy and the blue ball were never cleaned up.
name: Clean up the blue or yellow toy
behaviors:
  Find:  {name: Find the toy, parameters: {toy: {object: {kind: toy}}}}
  Clean: {name: Clean up, parameters: {toy: {object: {kind: toy}}}}
  Store: {name: Put away the cloth}
objects:
  blue_toy:   {kind: toy, color: blue}
  yellow_toy: {kind: toy, color: yellow}
  red_toy:    {kind: toy, color: red}
  blue_ball:  {kind: ball, color: blue}
demonstrations:
  - Find(toy=blue_toy) Clean(toy=blue_toy) Store
  - Find(toy=yellow_toy) Clean(toy=yellow_toy) Store
  - Find(toy=blue_toy) Clean(toy=blue_toy) Store
