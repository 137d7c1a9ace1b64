# The thesis's robot scenario robot-3 (Section 4.2.3), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/robot-3.yaml
name: "cookie dough, NAO robot scenario 3"
behaviors:                 # Table 4.2
  Su: {name: Add Sugar, amounts: [1], unit: cup}
  F:  {name: Add Flour, amounts: [1], unit: cup}
  CC: {name: Add Chocolate Chips, amounts: [1], unit: cup}
  St: {name: Stir, amounts: [1, 2, 3, 4], unit: time}
demonstrations:
  - F(1) Su(1) St(1) CC(1)
  - Su(1) St(1) CC(1) F(1)
  - Su(1) F(1) St(1) CC(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: robot-3
  section: "4.2.3"
  shows: "generalization 1.3.1 on the NAO robot: Su before CC, never immediately before"
  output: "Su(1) St(1) CC(1) F(1)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "Su(1) F(1) St(1) CC(1)"
    - "Su(1) St(1) CC(1) F(1)"
