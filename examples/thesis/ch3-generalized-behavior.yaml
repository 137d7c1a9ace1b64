# The thesis's chapter 3 example ch3-generalized-behavior (Section 3.3 (Figure 3.5)), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/ch3-generalized-behavior.yaml
name: "Chapter 3: a generalized behavior"
demonstrations:
  - a b c d e
  - c a b e d
  - e c d a b
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: ch3-generalized-behavior
  section: "3.3 (Figure 3.5)"
  shows: "a always right before b: one generalized behavior a+b"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "a(1) b(1) c(1) d(1) e(1)"
    - "c(1) a(1) b(1) e(1) d(1)"
    - "e(1) c(1) d(1) a(1) b(1)"
  generalized_behaviors: [[a, b]]
