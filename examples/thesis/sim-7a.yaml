# The thesis's simulation scenario sim-7a (Section 4.1.7, example 1), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/sim-7a.yaml
name: "cookie dough, simulation scenario 7a"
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
  - Su(0.5) Sa(1) BSo(1) F(2) CC(2) St(1) St(2) St(1) St(1) BSu(1) V(1) B(2) E(2) St(3) St(2)
  - BSu(1) BSo(1) E(2) Sa(1) CC(2) St(1) St(1) St(3) V(1) F(2) B(2) Su(0.5) St(2) St(2) St(1)
  - B(2) V(1) E(2) BSu(1) Su(0.5) St(2) St(2) St(1) F(2) BSo(1) CC(2) Sa(1) St(2) St(2) St(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: sim-7a
  section: "4.1.7, example 1"
  shows: "generalization 3: stirring repeated until 5 times, in two places"
  output: "BSu(1) BSo(1) E(2) Sa(1) CC(2) St(4) St(1) V(1) F(2) B(2) Su(0.5) St(4) St(1)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "B(2) V(1) E(2) BSu(1) Su(0.5) St(4) St(1) F(2) BSo(1) CC(2) Sa(1) St(4) St(1)"
    - "BSu(1) BSo(1) E(2) Sa(1) CC(2) St(4) St(1) V(1) F(2) B(2) Su(0.5) St(4) St(1)"
    - "Su(0.5) Sa(1) BSo(1) F(2) CC(2) St(4) St(1) BSu(1) V(1) B(2) E(2) St(4) St(1)"
  helper: ["0: B(2)", "5: St(2)"]
  helper_output: "B(2) V(1) E(2) BSu(1) Su(0.5) St(2) St(3) F(2) BSo(1) CC(2) Sa(1) St(4) St(1)"
  note: "The source text cuts the second demonstration after 'CC(2) St(1) St(1)'. It is completed here from the thesis's output (which follows it: V F B Su after the first stirring) and from the text (St repeated five times in two places in each demonstration); only the split of each five stirs is invented."
