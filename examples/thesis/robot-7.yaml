# The thesis's robot scenario robot-7 (Section 4.2.6), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/robot-7.yaml
name: "cookie dough, NAO robot scenario 7"
behaviors:                 # Table 4.2
  Su: {name: Add Sugar, amounts: [1], unit: cup}
  F:  {name: Add Flour, amounts: [1], unit: cup}
  CC: {name: Add Chocolate Chips, amounts: [1], unit: cup}
  St: {name: Stir, amounts: [1, 2, 3, 4], unit: time}
demonstrations:
  - F(1) Su(1) St(1) St(1) St(1) St(1) CC(1)
  - Su(1) St(1) St(1) St(1) St(1) F(1) CC(1)
  - CC(1) F(1) Su(1) St(1) St(1) St(1) St(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: robot-7
  section: "4.2.6"
  shows: "generalization 3 on the NAO robot: stir 4 times"
  output: "F(1) Su(1) St(4) CC(1)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "CC(1) F(1) Su(1) St(4)"
    - "F(1) Su(1) St(4) CC(1)"
    - "Su(1) St(4) F(1) CC(1)"
  note: "The source text shows three stirs in the first and third demonstrations and four in the second, but says St was repeated four times and prints St(4); the damaged lines are read as four stirs each."
