"""precon: teach a robot a task from a handful of demonstrations.

precon implements *Learning to Generalize from Demonstrations* (Browne and
Nicolescu, 2012): per behavior a precondition graph of the histories that
preceded it, generalized behaviors for steps that always come together,
relevance filtering and repeats aggregated into totals. This package is the
C++ library in-process (no subprocess, no JSON in between); see
docs/python.md.

Learn and execute::

    import precon
    model = precon.load("examples/thesis/sim-7a.yaml")     # a task or model file
    execution = model.run(seed=0, helpers=[(5, "St(2)")])
    print(execution.outcome, [str(s) for s in execution.steps])

    task = precon.Task(demonstrations=["F(2) St(1)", "St(3) F(1) F(1)"])
    model = task.learn()
    model.save("model.json")                # precon.load_model("model.json")

A robot's control loop::

    session = model.session(seed=0)
    while (step := session.next()) is not None:
        robot.do(step)                      # your robot
        session.record(step, "robot")       # or record("E(1)", "helper")

What was learned: ``model.explain()``, ``model.check("F(2) St(1)")``,
``model.graph(format="dot")``, ``model.precedence()`` (a networkx.DiGraph).
Event logs: ``precon.learn(df_or_path)`` (PM4Py's column names),
``precon.from_dataframe(df)``, ``model.to_dataframe()``, ``model.to_xes(path)``,
``model.to_csv(path)``, ``model.to_decl()`` (Declare) and
``model.check_log(df_or_path)``, a DataFrame of one conformance row per case.
Sharded learning on Dask: ``precon.dask.learn(bag_or_dataframe)``.

Amounts are exact: fractions.Fraction in and out, never float ("1/4" and
ints are accepted; a float only when it is exactly the decimal it prints as).
Event logs as DataFrames are the exception, as PM4Py reads them: a float64
``amount`` column, with the exact text as ``precon:amount`` where a float is
not its amount (1/3).
Errors: :class:`InputError` (bad input, with ``file``, ``line``, ``column``),
:class:`PreconSystemError` (an OSError), :class:`InternalError` (a bug).
"""

from functools import reduce as _reduce

from ._errors import InputError, InternalError, PreconSystemError
from . import _precon
from ._precon import (
    MODEL_FORMAT_VERSION,
    CheckResult,
    ExecutedStep,
    Execution,
    Model,
    Session,
    Step,
    Task,
    __version__,
    load,
    load_model,
    load_task,
    loads_model,
    parse_steps,
)
from ._frames import behavior_id, execution_to_dataframe, from_dataframe, task_to_dataframe
from ._mining import check_log as _check_log, learn

__all__ = [
    "CheckResult", "ExecutedStep", "Execution", "InputError", "InternalError",
    "MODEL_FORMAT_VERSION", "Model", "PreconSystemError", "Session", "Step", "Task",
    "__version__", "behavior_id", "from_dataframe", "learn", "load", "load_model",
    "load_task", "loads_model", "merge", "parse_steps",
]


def merge(*models: Model) -> Model:
    """The models' demonstrations, in this order, learned as one model.

    Exactly the model learned from all of them at once (``precon merge``):
    ``merge(a, b, c)`` is ``a.merge(b).merge(c)``. InputError when they are not
    the same task (thresholds or catalogues differ).
    """
    if not models:
        raise TypeError("merge: give at least one model")
    return _reduce(lambda a, b: a.merge(b), models)


def _precedence(self, order_support=1, confidence=None):
    """The learned precedence relation as a task graph (``graph --precedence``).

    A ``networkx.DiGraph`` from ``"START"`` to ``"END"`` over the instances
    (the transitive reduction); a generalized behavior's node has a
    ``members`` attribute, the steps it is made of in order. Without networkx
    installed, the list of edges ``[("START", "a"), ...]``.
    """
    graph = self._precedence_json(order_support, confidence)
    edges = [tuple(e) for e in graph["edges"]]
    try:
        import networkx
    except ImportError:
        return edges
    g = networkx.DiGraph()
    g.add_nodes_from(graph["nodes"])
    g.add_edges_from(edges)
    for node, members in graph.get("members", {}).items():
        if node in g:
            g.nodes[node]["members"] = members
    return g


# The Python half of the classes (the stubs declare these methods, so mypy
# takes the assignments for replacing a method).
Model.precedence = _precedence  # type: ignore[assignment]
Model.check_log = _check_log  # type: ignore[assignment]
Model.to_dataframe = task_to_dataframe  # type: ignore[assignment]
Task.to_dataframe = task_to_dataframe  # type: ignore[assignment]
Execution.to_dataframe = execution_to_dataframe  # type: ignore[assignment]

del _precedence, _check_log


def __getattr__(name):
    # precon.dask imports Dask: only when it is used (``import precon`` alone
    # needs neither Dask nor pandas).
    if name == "dask":
        import importlib

        return importlib.import_module(".dask", __name__)
    raise AttributeError(f"module 'precon' has no attribute {name!r}")


# help() and repr() say precon.InputError, not precon._errors.InputError (the
# extension's classes and functions are made in module "precon" already:
# python/src/module.cpp).
for _cls in (InputError, InternalError, PreconSystemError):
    _cls.__module__ = __name__
for _function in (learn, merge):
    _function.__module__ = __name__
del _cls, _function
