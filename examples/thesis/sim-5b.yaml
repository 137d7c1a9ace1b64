# The thesis's simulation scenario sim-5b (Section 4.1.5, example 2), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/sim-5b.yaml
name: "cookie dough, simulation scenario 5b"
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
  - BSo(1) N(2) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)
  - Sa(1) Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: sim-5b
  section: "4.1.5, example 2"
  shows: "generalization 2: N in 2 of 3 demonstrations is kept"
  output: "BSo(1) N(2) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "BSo(1) N(2) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)"
    - "E(2) B(2) Su(0.5) BSu(1) F(2) BSo(1) N(2) Sa(1) V(1) CC(2)"
    - "Sa(1) Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)"
  removed_behaviors: []
  helper: ["0: Sa(1)"]
  helper_output: "Sa(1) Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)"
  note: "The source text lists only the first two; the third is reconstructed from the thesis's helper run, which starts with Sa and has no nuts."
