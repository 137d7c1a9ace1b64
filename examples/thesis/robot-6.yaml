# The thesis's robot scenario robot-6 (Section 4.2.5), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/robot-6.yaml
name: "cookie dough, NAO robot scenario 6"
behaviors:                 # Table 4.2
  Su: {name: Add Sugar, amounts: [1], unit: cup}
  F:  {name: Add Flour, amounts: [1], unit: cup}
  CC: {name: Add Chocolate Chips, amounts: [1], unit: cup}
  St: {name: Stir, amounts: [1, 2, 3, 4], unit: time}
demonstrations:
  - CC(1) F(1) St(1) Su(1)
  - Su(1) CC(1) St(1) F(1)
  - F(1) Su(1) St(1) CC(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: robot-6
  section: "4.2.5"
  shows: "generalization 1.3.3 on the NAO robot: St always 3rd"
  output: "Su(1) CC(1) St(1) F(1)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "CC(1) F(1) St(1) Su(1)"
    - "F(1) Su(1) St(1) CC(1)"
    - "Su(1) CC(1) St(1) F(1)"
  note: "The thesis prints 'Su CC St F', the second demonstration; any of the three may be drawn."
