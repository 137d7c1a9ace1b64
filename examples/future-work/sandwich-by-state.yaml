# A choice between behaviors made by the state of the world (the thesis,
# Chapter 5: "choose a behavior in the case where two or more behaviors
# qualify for the next behavior"): the teacher made a ham sandwich when
# there was ham in the fridge, a tuna one when there was none.
name: Make a sandwich with what is in the fridge
behaviors:
  Bread: {name: Take bread}
  Ham:   {name: Add ham}
  Tuna:  {name: Add tuna}
  Close: {name: Close the sandwich}
objects:
  fridge: {kind: fridge}
demonstrations:
  - steps: Bread Ham Close
    state: {fridge: {ham: true}}
  - steps: Bread Tuna Close
    state: {fridge: {ham: false}}
  - steps: Bread Ham Close
    state: {fridge: {ham: true}}
  - steps: Bread Tuna Close
    state: {fridge: {ham: false}}
