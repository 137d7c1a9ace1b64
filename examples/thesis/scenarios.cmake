# The thesis's experiments (Chapter 3 examples and Chapter 4 scenarios), in
# the order `precon demo` shows them.
set(PRECON_THESIS_SCENARIOS
  ch3-precondition-graphs.yaml
  ch3-repeated-behavior.yaml
  ch3-generalized-behavior.yaml
  sim-1.yaml
  sim-2a.yaml
  sim-2b.yaml
  sim-3.yaml
  sim-4.yaml
  sim-5a.yaml
  sim-5b.yaml
  sim-6.yaml
  sim-7a.yaml
  sim-7b.yaml
  robot-1.yaml
  robot-2a.yaml
  robot-2b.yaml
  robot-3.yaml
  robot-4.yaml
  robot-6.yaml
  robot-7.yaml
)
list(TRANSFORM PRECON_THESIS_SCENARIOS PREPEND "${CMAKE_CURRENT_LIST_DIR}/")
