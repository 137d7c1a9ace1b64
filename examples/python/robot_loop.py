"""The README's robot loop from Python: a learned task executed step by step,
with a person who helps (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/robot_loop.py [TASK]

The robot asks the session for the next step, does it, and records it; after
5 steps a helper adds 2 stirs, and the robot completes what is left of the
stirring and carries on. The result is what ``precon run TASK --helper
"5: St(2)"`` prints.
"""

import sys
from pathlib import Path

import precon

HERE = Path(__file__).resolve().parent
task = sys.argv[1] if len(sys.argv) > 1 else str(HERE.parent / "thesis" / "sim-7a.yaml")

model = precon.load(task)
session = model.session(seed=0)
helper = {5: precon.Step("St", 2)}  # after 5 steps in total, the helper stirs twice

done = 0
while (step := session.next()) is not None:
    if done in helper:
        outcome = session.record(helper.pop(done), "helper")
        print(f"helper: St(2) -> {outcome}")
    else:
        print(f"robot:  {step}  ({step.behavior}, amount {step.amount})")
        outcome = session.record(step, "robot")
    done += 1

state = session.state()
print(f"outcome: {state.outcome} ({len(state.steps)} steps)")
print(str(state))
same = model.run(seed=0, helpers=[(5, "St(2)")])
assert str(same) == str(state), (str(same), str(state))
print("same as model.run(helpers=[(5, 'St(2)')]): yes")
