# The thesis's simulation scenario sim-5a (Section 4.1.5, example 1), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/sim-5a.yaml
name: "cookie dough, simulation scenario 5a"
threshold: 0.5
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
  - E(2) B(2) Su(0.5) BSu(1) F(2) BSo(1) N(2) Sa(1) V(1) CC(2)
  - Sa(1) Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)
  - BSo(1) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: sim-5a
  section: "4.1.5, example 1"
  shows: "generalization 2: N in 1 of 3 demonstrations is irrelevant and removed"
  output: "E(2) B(2) Su(0.5) BSu(1) F(2) BSo(1) Sa(1) V(1) CC(2)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "BSo(1) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)"
    - "E(2) B(2) Su(0.5) BSu(1) F(2) BSo(1) Sa(1) V(1) CC(2)"
    - "Sa(1) Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)"
  removed_behaviors: [N]
  helper: ["0: BSo(1)"]
  helper_output: "BSo(1) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)"
  note: "Printed sequence missing from the source text; it must be the third demonstration, the only one that starts with BSo."
