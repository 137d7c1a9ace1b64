# A sensing task: a catalogue and a scene, no demonstrations (issue 20, item 18):
# segment and learn --tracks take it; run, learn without --tracks refuse it.
name: "cookie dough, NAO robot kitchen"
behaviors:                 # Table 4.2
  Su: {name: Add Sugar, amounts: [1], unit: cup}
  F:  {name: Add Flour, amounts: [1], unit: cup}
  CC: {name: Add Chocolate Chips, amounts: [1], unit: cup}
  St: {name: Stir, amounts: [1, 2, 3, 4], unit: time}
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
