# Choosing by the state of the world (the thesis, Chapter 5: "our system
# could create a better execution sequence for the current environment if
# the state of the environment was recorded before a behavior was
# executed"). The teacher always took the nearest empty bowl; which bowls
# are empty, and how far each is, differ between demonstrations.
name: Pour into the nearest empty bowl
behaviors:
  Take: {name: Take a bowl, parameters: {bowl: {object: {kind: bowl}}}}
  Pour: {name: Pour the flour, parameters: {bowl: {object: {kind: bowl}}}}
objects:
  bowl_1: {kind: bowl}
  bowl_2: {kind: bowl}
  bowl_3: {kind: bowl}
demonstrations:
  - steps: Take(bowl=bowl_2) Pour(bowl=bowl_2)
    state: {bowl_1: {empty: false, distance: 0.2}, bowl_2: {empty: true, distance: 0.3}, bowl_3: {empty: true, distance: 0.5}}
  - steps: Take(bowl=bowl_1) Pour(bowl=bowl_1)
    state: {bowl_1: {empty: true, distance: 0.4}, bowl_2: {empty: false, distance: 0.1}, bowl_3: {empty: true, distance: 0.6}}
  - steps: Take(bowl=bowl_3) Pour(bowl=bowl_3)
    state: {bowl_1: {empty: true, distance: 0.5}, bowl_2: {empty: true, distance: 0.7}, bowl_3: {empty: true, distance: 0.2}}
  - steps: Take(bowl=bowl_3) Pour(bowl=bowl_3)
    state: {bowl_1: {empty: false, distance: 0.1}, bowl_2: {empty: true, distance: 0.9}, bowl_3: {empty: true, distance: 0.3}}
