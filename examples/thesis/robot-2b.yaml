# The thesis's robot scenario robot-2b (Section 4.2.2, example 2), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/robot-2b.yaml
name: "cookie dough, NAO robot scenario 2b"
behaviors:                 # Table 4.2
  Su: {name: Add Sugar, amounts: [1], unit: cup}
  F:  {name: Add Flour, amounts: [1], unit: cup}
  CC: {name: Add Chocolate Chips, amounts: [1], unit: cup}
  St: {name: Stir, amounts: [1, 2, 3, 4], unit: time}
demonstrations:
  - F(1) Su(1) CC(1) St(1)
  - Su(1) F(1) St(1) CC(1)
  - CC(1) St(1) F(1) Su(1)
  - Su(1) F(1) CC(1) St(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: robot-2b
  section: "4.2.2, example 2"
  shows: "generalization 1.2 on the NAO robot: Su starts 2 of 4 demonstrations"
  output: "Su(1) F(1) St(1) CC(1)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "Su(1) F(1) CC(1) St(1)"
    - "Su(1) F(1) St(1) CC(1)"
