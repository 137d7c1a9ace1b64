# The thesis's NAO robot setup (Section 4.2, Figure 4.7): four colored bowls
# within the robot's reach, a Kinect tracking the teacher's hand. The scene
# says what each bowl means: touching a bowl for min_contact seconds is one
# step of its behavior with its amount (docs/sensing.md).
#
#   precon generate-tracks examples/nao-kitchen.yaml "F(1) Su(1) CC(1) St(1)" -o demo.csv
#   precon segment demo.csv --task examples/nao-kitchen.yaml
#   precon learn examples/nao-kitchen.yaml --tracks demo.csv -o model.json
name: "cookie dough, NAO robot kitchen"
behaviors:                 # Table 4.2
  Su: {name: Add Sugar, amounts: [1], unit: cup}
  F:  {name: Add Flour, amounts: [1], unit: cup}
  CC: {name: Add Chocolate Chips, amounts: [1], unit: cup}
  St: {name: Stir, amounts: [1, 2, 3, 4], unit: time}
demonstrations:            # robot scenario 2a (Section 4.2.2)
  - F(1) Su(1) CC(1) St(1)
  - Su(1) F(1) St(1) CC(1)
  - CC(1) St(1) F(1) Su(1)
scene:
  min_contact: 1.0         # seconds of contact that make a step
  hysteresis: 0.25         # a contact ends beyond radius * 1.25 (edge jitter)
  max_gap: 0.3             # an absence shorter than this keeps the contact
  home: [0.0, -0.10]       # where the hand rests (generated tracks)
  # One row of bowls in front of the robot, x to its left, y away from it.
  # Each contact makes one step with the bowl's amount: stirring four times,
  # St(4), is four contacts with the mixing bowl, St(1) St(1) St(1) St(1),
  # which the learner aggregates (Section 3.2), as in robot scenario 7.
  objects:
    sugar_bowl:     {at: [-0.30, 0.25], radius: 0.07, behavior: Su, amount: 1}
    flour_bowl:     {at: [-0.10, 0.25], radius: 0.07, behavior: F,  amount: 1}
    chocolate_bowl: {at: [ 0.10, 0.25], radius: 0.07, behavior: CC, amount: 1}
    mixing_bowl:    {at: [ 0.35, 0.25], radius: 0.10, behavior: St, amount: 1}
