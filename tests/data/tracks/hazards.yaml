# The scene of the hand-written hazard logs in this directory (README.md).
# b and c overlap: their centers are 0.15 m apart, their radii 0.10 m.
name: "sensing hazards"
behaviors:
  A: {name: Touch a}
  B: {name: Touch b}
  C: {name: Touch c}
demonstrations:
  - A(1) B(1) C(1)
scene:
  min_contact: 1.0
  hysteresis: 0.25
  max_gap: 0.4
  objects:
    a: {at: [0.00, 0.00], radius: 0.10, behavior: A, amount: 1}
    b: {at: [0.50, 0.00], radius: 0.10, behavior: B, amount: 1}
    c: {at: [0.65, 0.00], radius: 0.10, behavior: C, amount: 1}
