# The thesis's robot scenario robot-1 (Section 4.2.1), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/robot-1.yaml
name: "cookie dough, NAO robot scenario 1"
behaviors:                 # Table 4.2
  Su: {name: Add Sugar, amounts: [1], unit: cup}
  F:  {name: Add Flour, amounts: [1], unit: cup}
  CC: {name: Add Chocolate Chips, amounts: [1], unit: cup}
  St: {name: Stir, amounts: [1, 2, 3, 4], unit: time}
demonstrations:
  - F(1) Su(1) CC(1) St(1)
  - F(1) Su(1) CC(1) St(1)
  - F(1) Su(1) CC(1) St(1)
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: robot-1
  section: "4.2.1"
  shows: "generalization 1.1 on the NAO robot; the teacher adds the chocolate chips"
  output: "F(1) Su(1) CC(1) St(1)"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "F(1) Su(1) CC(1) St(1)"
  helper: ["2: CC(1)"]
  helper_robot_steps: "F(1) Su(1) St(1)"
