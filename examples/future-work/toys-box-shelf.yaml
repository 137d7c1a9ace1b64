# "Put all the yellow toys in the box and put all the other toys on the
# shelf" (the thesis, Chapter 5: universal quantifiers). Each demonstration
# starts from its own scene (the state before its first step: the objects
# present); the number of toys differs, so what is learned is "every toy",
# not a count, and where each goes is chosen by the toy's color.
name: Put all the yellow toys in the box and all the other toys on the shelf
behaviors:
  Open:  {name: Open the box}
  Put:   {name: Put away, parameters: {toy: {object: {kind: toy}}, place: {object: {kind: place}}}}
  Close: {name: Close the box}
objects:
  duck:   {kind: toy, color: yellow}
  banana: {kind: toy, color: yellow}
  star:   {kind: toy, color: yellow}
  car:    {kind: toy, color: red}
  frog:   {kind: toy, color: green}
  ball:   {kind: toy, color: blue}
  box:    {kind: place}
  shelf:  {kind: place}
demonstrations:
  - "[duck car box shelf] Open Put(toy=duck, place=box) Put(toy=car, place=shelf) Close"
  - "[duck banana frog box shelf] Open Put(toy=frog, place=shelf) Put(toy=duck, place=box) Put(toy=banana, place=box) Close"
  - "[star car ball frog box shelf] Open Put(toy=star, place=box) Put(toy=ball, place=shelf) Put(toy=car, place=shelf) Put(toy=frog, place=shelf) Close"
