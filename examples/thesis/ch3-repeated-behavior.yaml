# The thesis's chapter 3 example ch3-repeated-behavior (Section 3.3 (Figure 3.4)), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/ch3-repeated-behavior.yaml
name: "Chapter 3: a repeated behavior"
demonstrations:
  - a b c f d e f g
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: ch3-repeated-behavior
  section: "3.3 (Figure 3.4)"
  shows: "A behavior that occurs twice: its graph points back to its root"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "a(1) b(1) c(1) f(1) d(1) e(1) f(1) g(1)"
  note: "f's graph holds the branch a-b-c (c points back to the root f) continued by d-e (final)."
