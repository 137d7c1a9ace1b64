# The thesis's chapter 3 example ch3-precondition-graphs (Section 3.3, 3.4 (Figures 3.1-3.3)), from
# Browne & Nicolescu (2012). Run it: precon run examples/thesis/ch3-precondition-graphs.yaml
name: "Chapter 3: precondition graphs"
demonstrations:
  - a b c d
  - c a d b
  - c d b a
thesis:                      # what the thesis shows; read by precon demo and the tests
  id: ch3-precondition-graphs
  section: "3.3, 3.4 (Figures 3.1-3.3)"
  shows: "Chapter 3 worked example: building precondition graphs and using them (t0..t3)"
  output: "c d b a"
  valid_outputs:              # every sequence the algorithm can produce (ties broken either way)
    - "c(1) a(1) d(1) b(1)"
    - "c(1) d(1) b(1) a(1)"
