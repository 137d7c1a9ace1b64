# The thesis's simulation scenario sim-6 (Section 4.1.6), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/sim-6.yaml
name: "cookie dough, simulation scenario 6"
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
  - CC(2) BSu(1) BSo(1) F(2) B(2) Su(0.5) Sa(1) V(1) E(2)
  - V(1) CC(2) F(2) Sa(1) B(2) BSu(1) E(2) Su(0.5) BSo(1)
  - Sa(1) Su(0.5) E(2) V(1) B(2) BSo(1) F(2) BSu(1) CC(2)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: sim-6
  section: "4.1.6"
  shows: "generalization 1.3.3: B always at the same position (5th)"
  output: "Sa(1) Su(0.5) E(2) V(1) B(2) BSo(1) F(2) BSu(1) CC(2)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "CC(2) BSu(1) BSo(1) F(2) B(2) Su(0.5) Sa(1) V(1) E(2)"
    - "Sa(1) Su(0.5) E(2) V(1) B(2) BSo(1) F(2) BSu(1) CC(2)"
    - "V(1) CC(2) F(2) Sa(1) B(2) BSu(1) E(2) Su(0.5) BSo(1)"
  helper: ["0: V(1)"]
  helper_output: "V(1) CC(2) F(2) Sa(1) B(2) BSu(1) E(2) Su(0.5) BSo(1)"
