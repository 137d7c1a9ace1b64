# Derived by tests/tools/reference_outputs.py from ../shared/thesis/scenarios.yaml
# (all tie-breaks enumerated; helper_robot_steps[i] belongs to helper_outputs[i])
scenarios:
  ch3-precondition-graphs:
    units: ["a", "b", "c", "d"]
    removed: []
    valid_outputs:
      - "c(1) a(1) d(1) b(1)"
      - "c(1) d(1) b(1) a(1)"
  ch3-repeated-behavior:
    units: ["a+b+c", "d+e", "f", "g"]
    removed: []
    valid_outputs:
      - "a(1) b(1) c(1) f(1) d(1) e(1) f(1) g(1)"
  ch3-generalized-behavior:
    units: ["a+b", "c", "d", "e"]
    removed: []
    valid_outputs:
      - "a(1) b(1) c(1) d(1) e(1)"
      - "c(1) a(1) b(1) e(1) d(1)"
      - "e(1) c(1) d(1) a(1) b(1)"
  sim-1:
    units: ["F+Sa+BSo+B+BSu+Su+V+E+CC"]
    removed: []
    valid_outputs:
      - "F(2) Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(2) CC(2)"
    helper: ["7: E(1)"]
    helper_outputs:
      - "F(2) Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(1) E(1) CC(2)"
    helper_robot_steps:
      - "F(2) Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(1) CC(2)"
    helper_outcome: done
  sim-2a:
    units: ["B", "BSo", "BSu", "CC", "E", "F", "Sa", "Su", "V"]
    removed: []
    valid_outputs:
      - "BSo(1) E(2) BSu(1) V(1) Su(0.5) Sa(1) CC(2) B(2) F(2)"
      - "CC(2) V(1) F(2) BSu(1) E(2) Su(0.5) B(2) Sa(1) BSo(1)"
      - "F(2) Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(2) CC(2)"
    helper: ["0: F(2)"]
    helper_outputs:
      - "F(2) Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(2) CC(2)"
    helper_robot_steps:
      - "Sa(1) BSo(1) B(2) BSu(1) Su(0.5) V(1) E(2) CC(2)"
    helper_outcome: done
  sim-2b:
    units: ["B", "BSo", "BSu", "CC", "E", "F", "Sa", "Su", "V"]
    removed: []
    valid_outputs:
      - "B(2) E(2) CC(2) BSo(1) Sa(1) Su(0.5) F(2) V(1) BSu(1)"
      - "B(2) E(2) CC(2) Sa(1) BSo(1) BSu(1) F(2) V(1) Su(0.5)"
    helper: ["3: BSo(1)"]
    helper_outputs:
      - "B(2) E(2) CC(2) BSo(1) Sa(1) Su(0.5) F(2) V(1) BSu(1)"
    helper_robot_steps:
      - "B(2) E(2) CC(2) Sa(1) Su(0.5) F(2) V(1) BSu(1)"
    helper_outcome: done
  sim-3:
    units: ["B", "BSo", "BSu", "CC", "E", "F", "Sa", "Su", "V"]
    removed: []
    valid_outputs:
      - "BSo(1) F(2) BSu(1) Sa(1) CC(2) E(2) B(2) Su(0.5) V(1)"
      - "CC(2) Sa(1) V(1) Su(0.5) BSu(1) B(2) BSo(1) E(2) F(2)"
      - "Su(0.5) V(1) B(2) CC(2) Sa(1) F(2) BSu(1) E(2) BSo(1)"
    helper: ["0: BSo(1)"]
    helper_outputs:
      - "BSo(1) F(2) BSu(1) Sa(1) CC(2) E(2) B(2) Su(0.5) V(1)"
    helper_robot_steps:
      - "F(2) BSu(1) Sa(1) CC(2) E(2) B(2) Su(0.5) V(1)"
    helper_outcome: done
  sim-4:
    units: ["B+E+V", "CC", "F+Sa+BSo+BSu", "Su"]
    removed: []
    valid_outputs:
      - "B(2) E(2) V(1) Su(0.5) CC(2) F(2) Sa(1) BSo(1) BSu(1)"
      - "CC(2) F(2) Sa(1) BSo(1) BSu(1) B(2) E(2) V(1) Su(0.5)"
      - "F(2) Sa(1) BSo(1) BSu(1) Su(0.5) CC(2) B(2) E(2) V(1)"
    helper: ["0: CC(2)", "5: B(1)"]
    helper_outputs:
      - "CC(2) F(2) Sa(1) BSo(1) BSu(1) B(1) B(1) E(2) V(1) Su(0.5)"
    helper_robot_steps:
      - "F(2) Sa(1) BSo(1) BSu(1) B(1) E(2) V(1) Su(0.5)"
    helper_outcome: done
  sim-5a:
    units: ["B", "BSo", "BSu", "CC", "E", "F", "Sa", "Su", "V"]
    removed: ["N"]
    valid_outputs:
      - "BSo(1) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)"
      - "E(2) B(2) Su(0.5) BSu(1) F(2) BSo(1) Sa(1) V(1) CC(2)"
      - "Sa(1) Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)"
    helper: ["0: BSo(1)"]
    helper_outputs:
      - "BSo(1) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)"
    helper_robot_steps:
      - "BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)"
    helper_outcome: done
  sim-5b:
    units: ["B", "BSo", "BSu", "CC", "E", "F", "N", "Sa", "Su", "V"]
    removed: []
    valid_outputs:
      - "BSo(1) N(2) BSu(1) B(2) CC(2) E(2) F(2) Sa(1) Su(0.5) V(1)"
      - "E(2) B(2) Su(0.5) BSu(1) F(2) BSo(1) N(2) Sa(1) V(1) CC(2)"
      - "Sa(1) Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)"
    helper: ["0: Sa(1)"]
    helper_outputs:
      - "Sa(1) Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)"
    helper_robot_steps:
      - "Su(0.5) E(2) CC(2) BSo(1) F(2) V(1) B(2) BSu(1)"
    helper_outcome: done
  sim-6:
    units: ["B", "BSo", "BSu", "CC", "E", "F", "Sa", "Su", "V"]
    removed: []
    valid_outputs:
      - "CC(2) BSu(1) BSo(1) F(2) B(2) Su(0.5) Sa(1) V(1) E(2)"
      - "Sa(1) Su(0.5) E(2) V(1) B(2) BSo(1) F(2) BSu(1) CC(2)"
      - "V(1) CC(2) F(2) Sa(1) B(2) BSu(1) E(2) Su(0.5) BSo(1)"
    helper: ["0: V(1)"]
    helper_outputs:
      - "V(1) CC(2) F(2) Sa(1) B(2) BSu(1) E(2) Su(0.5) BSo(1)"
    helper_robot_steps:
      - "CC(2) F(2) Sa(1) B(2) BSu(1) E(2) Su(0.5) BSo(1)"
    helper_outcome: done
  sim-7a:
    units: ["B", "BSo", "BSu", "CC", "E", "F", "Sa", "St", "Su", "V"]
    removed: []
    valid_outputs:
      - "B(2) V(1) E(2) BSu(1) Su(0.5) St(4) St(1) F(2) BSo(1) CC(2) Sa(1) St(4) St(1)"
      - "BSu(1) BSo(1) E(2) Sa(1) CC(2) St(4) St(1) V(1) F(2) B(2) Su(0.5) St(4) St(1)"
      - "Su(0.5) Sa(1) BSo(1) F(2) CC(2) St(4) St(1) BSu(1) V(1) B(2) E(2) St(4) St(1)"
    helper: ["0: B(2)", "5: St(2)"]
    helper_outputs:
      - "B(2) V(1) E(2) BSu(1) Su(0.5) St(2) St(3) F(2) BSo(1) CC(2) Sa(1) St(4) St(1)"
    helper_robot_steps:
      - "V(1) E(2) BSu(1) Su(0.5) St(3) F(2) BSo(1) CC(2) Sa(1) St(4) St(1)"
    helper_outcome: done
  sim-7b:
    units: ["B", "BSo", "BSu", "CC", "E", "F", "Sa", "Su", "V"]
    removed: []
    valid_outputs:
      - "CC(2) V(1) BSu(1) BSo(1) Su(0.5) E(2) F(2) F(0.5) Sa(1)"
      - "E(2) BSo(1) Sa(1) B(2) F(2) F(0.5) BSu(1) V(1) CC(2) Su(0.5)"
      - "Su(0.5) F(2) F(0.5) BSu(1) Sa(1) B(2) V(1) E(2) BSo(1) CC(2)"
    helper: ["0: Su(0.5)", "1: F(1)"]
    helper_outputs:
      - "Su(0.5) F(1) F(1) F(0.5) BSu(1) Sa(1) B(2) V(1) E(2) BSo(1) CC(2)"
    helper_robot_steps:
      - "F(1) F(0.5) BSu(1) Sa(1) B(2) V(1) E(2) BSo(1) CC(2)"
    helper_outcome: done
  robot-1:
    units: ["F+Su+CC+St"]
    removed: []
    valid_outputs:
      - "F(1) Su(1) CC(1) St(1)"
    helper: ["2: CC(1)"]
    helper_outputs:
      - "F(1) Su(1) CC(1) St(1)"
    helper_robot_steps:
      - "F(1) Su(1) St(1)"
    helper_outcome: done
  robot-2a:
    units: ["CC", "F", "St", "Su"]
    removed: []
    valid_outputs:
      - "CC(1) St(1) F(1) Su(1)"
      - "F(1) Su(1) CC(1) St(1)"
      - "Su(1) F(1) St(1) CC(1)"
  robot-2b:
    units: ["CC", "F", "St", "Su"]
    removed: []
    valid_outputs:
      - "Su(1) F(1) CC(1) St(1)"
      - "Su(1) F(1) St(1) CC(1)"
  robot-3:
    units: ["F", "St+CC", "Su"]
    removed: []
    valid_outputs:
      - "Su(1) F(1) St(1) CC(1)"
      - "Su(1) St(1) CC(1) F(1)"
  robot-4:
    units: ["CC", "St", "Su+F"]
    removed: []
    valid_outputs:
      - "CC(1) St(1) Su(1) F(1)"
      - "CC(1) Su(1) F(1) St(1)"
  robot-6:
    units: ["CC", "F", "St", "Su"]
    removed: []
    valid_outputs:
      - "CC(1) F(1) St(1) Su(1)"
      - "F(1) Su(1) St(1) CC(1)"
      - "Su(1) CC(1) St(1) F(1)"
  robot-7:
    units: ["CC", "F", "Su+St"]
    removed: []
    valid_outputs:
      - "CC(1) F(1) Su(1) St(4)"
      - "F(1) Su(1) St(4) CC(1)"
      - "Su(1) St(4) F(1) CC(1)"
