# The thesis's simulation scenario sim-3 (Section 4.1.3), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/sim-3.yaml
name: "cookie dough, simulation scenario 3"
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
  - CC(2) Sa(1) V(1) Su(0.5) BSu(1) B(2) BSo(1) E(2) F(2)
  - BSo(1) F(2) BSu(1) Sa(1) CC(2) E(2) B(2) Su(0.5) V(1)
  - Su(0.5) V(1) B(2) CC(2) Sa(1) F(2) BSu(1) E(2) BSo(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: sim-3
  section: "4.1.3"
  shows: "generalization 1.3.1: Sa always before E, never immediately before"
  output: "CC(2) Sa(1) V(1) Su(0.5) BSu(1) B(2) BSo(1) E(2) F(2)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "BSo(1) F(2) BSu(1) Sa(1) CC(2) E(2) B(2) Su(0.5) V(1)"
    - "CC(2) Sa(1) V(1) Su(0.5) BSu(1) B(2) BSo(1) E(2) F(2)"
    - "Su(0.5) V(1) B(2) CC(2) Sa(1) F(2) BSu(1) E(2) BSo(1)"
  helper: ["0: BSo(1)"]
  helper_output: "BSo(1) F(2) BSu(1) Sa(1) CC(2) E(2) B(2) Su(0.5) V(1)"
  note: "Printed sequence missing from the source text, which says it was similar to the first demonstration."
