# The thesis's simulation scenario sim-2a (Section 4.1.2, example 1), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/sim-2a.yaml
name: "cookie dough, simulation scenario 2a"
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
  - F(2) Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(2) CC(2)
  - CC(2) V(1) F(2) BSu(1) E(2) Su(0.5) B(2) Sa(1) BSo(1)
  - BSo(1) E(2) BSu(1) V(1) Su(0.5) Sa(1) CC(2) B(2) F(2)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: sim-2a
  section: "4.1.2, example 1"
  shows: "generalization 1.2: the order is not important"
  output: "BSo(1) E(2) BSu(1) V(1) Su(0.5) Sa(1) CC(2) B(2) F(2)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "BSo(1) E(2) BSu(1) V(1) Su(0.5) Sa(1) CC(2) B(2) F(2)"
    - "CC(2) V(1) F(2) BSu(1) E(2) Su(0.5) B(2) Sa(1) BSo(1)"
    - "F(2) Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(2) CC(2)"
  helper: ["0: F(2)"]
  helper_output: "F(2) Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(2) CC(2)"
  note: "The printed sequence is missing from the source text, which says it was similar to the third demonstration; the line above is that demonstration. Missing from the source text; it must be the first demonstration, the only one that starts with F."
