# The thesis's simulation scenario sim-4 (Section 4.1.4), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/sim-4.yaml
name: "cookie dough, simulation scenario 4"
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
  - CC(2) F(2) Sa(1) BSo(1) BSu(1) B(2) E(2) V(1) Su(0.5)
  - F(2) Sa(1) BSo(1) BSu(1) Su(0.5) CC(2) B(2) E(2) V(1)
  - B(2) E(2) V(1) Su(0.5) CC(2) F(2) Sa(1) BSo(1) BSu(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: sim-4
  section: "4.1.4"
  shows: "generalization 1.3.2: steps in strict consecutive order (generalized behaviors)"
  output: "B(2) E(2) V(1) Su(0.5) CC(2) F(2) Sa(1) BSo(1) BSu(1)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "B(2) E(2) V(1) Su(0.5) CC(2) F(2) Sa(1) BSo(1) BSu(1)"
    - "CC(2) F(2) Sa(1) BSo(1) BSu(1) B(2) E(2) V(1) Su(0.5)"
    - "F(2) Sa(1) BSo(1) BSu(1) Su(0.5) CC(2) B(2) E(2) V(1)"
  generalized_behaviors: [[F, Sa, BSo, BSu], [B, E, V]]
  helper: ["0: CC(2)", "5: B(1)"]
  helper_output: "CC(2) F(2) Sa(1) BSo(1) BSu(1) B(1) B(1) E(2) V(1) Su(0.5)"
