# The thesis's simulation scenario sim-2b (Section 4.1.2, example 2), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/sim-2b.yaml
name: "cookie dough, simulation scenario 2b"
behaviors:                 # Table 4.1
  Su:  {name: Add Sugar, amounts: [0.5], unit: cup}
  Sa:  {name: Add Salt, amounts: [1], unit: tsp}
  BSo: {name: Add Baking Soda, amounts: [1], unit: tsp}
  F:   {name: Add Flour, amounts: [0.5, 1, 2], unit: cup}
  CC:  {name: Add Chocolate Chips, amounts: [0.5, 1, 2], unit: cup}
  BSu: {name: Add Brown Sugar, amounts: [1, 2], unit: cup}
  V:   {name: Add Vanilla, amounts: [1], unit: tsp}
  B:   {name: Add Butter, amounts: [0.5, 1, 2], unit: cup}
  E:   {name: Add Eggs, amounts: [1, 2], unit: egg}
  N:   {name: Add Nuts, amounts: [0.5, 1, 2], unit: cup}
  St:  {name: Stir, amounts: [1, 2, 3, 4], unit: time}
demonstrations:
  - BSo(1) Sa(1) Su(0.5) CC(2) E(2) F(2) BSu(1) B(2) V(1)
  - V(1) F(2) B(2) Su(0.5) E(2) CC(2) Sa(1) BSu(1) BSo(1)
  - B(2) E(2) CC(2) Sa(1) BSo(1) BSu(1) F(2) V(1) Su(0.5)
  - E(2) F(2) Su(0.5) BSu(1) CC(2) V(1) Sa(1) B(2) BSo(1)
  - B(2) E(2) CC(2) BSo(1) Sa(1) Su(0.5) F(2) V(1) BSu(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: sim-2b
  section: "4.1.2, example 2"
  shows: "generalization 1.2, five demonstrations: the most common start wins"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "B(2) E(2) CC(2) BSo(1) Sa(1) Su(0.5) F(2) V(1) BSu(1)"
    - "B(2) E(2) CC(2) Sa(1) BSo(1) BSu(1) F(2) V(1) Su(0.5)"
  helper: ["3: BSo(1)"]
  helper_output: "B(2) E(2) CC(2) BSo(1) Sa(1) Su(0.5) F(2) V(1) BSu(1)"
