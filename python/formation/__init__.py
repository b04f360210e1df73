"""formation: teams of differential-drive robots through cluttered terrain.

Load a scenario, step it or run it, with the thesis' controllers or with
controllers of your own written in Python (docs/python.md):

    import formation
    scn = formation.load("thesis/ch8-concave", set={"sim.max_time": 60})
    sim = formation.Simulation(scn)
    sim.step(100)
    print(sim.poses[0], sim.metrics()["arrived_count"])
"""

import os as _os

from . import _paths


def scenarios_dir():
    """Where the bundled scenarios are: $FORMATION_SCENARIOS if set, else
    the ones this package was built or installed with."""
    return _os.environ.get("FORMATION_SCENARIOS") or _paths.SCENARIOS


from ._core import (  # noqa: E402
    FileError,
    FormationTarget,
    MapError,
    Observation,
    Scenario,
    ScenarioError,
    Sensor,
    Simulation,
    SweepError,
    __version__,
    bundled,
    commit,
    load,
    parse,
    run,
    sweep,
)

# The name a run's file errors had before they became FileError; kept so
# that `except formation.RunError` still catches them.
RunError = FileError

__all__ = [
    "FileError",
    "FormationTarget",
    "MapError",
    "Observation",
    "RunError",
    "Scenario",
    "ScenarioError",
    "Sensor",
    "Simulation",
    "SweepError",
    "__version__",
    "bundled",
    "commit",
    "load",
    "parse",
    "run",
    "scenarios_dir",
    "sweep",
]
