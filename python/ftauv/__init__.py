"""ftauv: finite-time output-feedback trajectory tracking of AUVs, from Python.

The Rust toolkit's scenarios, vehicles, runs and Monte Carlo sweeps (the paper: *Finite-Time
Output Feedback Tracking Control for Autonomous Underwater Vehicles*, on Kambara):

>>> import ftauv
>>> s = ftauv.Scenario.preset("paper")          # Sec. V-A as data
>>> s.duration_s = 20.0
>>> r = ftauv.run(s, scheme="ft-output")        # the GIL is released while it runs
>>> r.summary["settle_s"]["e_r<0.05"]        # what summary.json holds
>>> r["e_r_norm"]                               # numpy arrays; r.to_pandas() a DataFrame
>>> res = ftauv.sweep("sweeps/paper-robustness.toml", executor=client.get_executor())
>>> ftauv.register_controller("my-pd", MyPd)     # a Python controller as a scheme
>>> sim = ftauv.Sim(sampled_scenario)            # the loop stepped from Python
>>> obs, info = sim.reset(); obs, info = sim.step(wrench)
>>> import ftauv.gym                             # gymnasium.make("ftauv/Tracking-v0")

Units are SI, frames as in the paper: inertial North-East-Down, body x forward, z down.
"""

from . import _native
from ._controller import Measurement, Target, register_controller
from ._document import Section
from ._objects import Scenario, Vehicle
from ._run import RunError, RunResult, run, schemes
from ._sim import Sim
from ._sweep import SweepResult, load, sweep, sweep_info

__version__: str = _native.__version__
#: The git commit of the Rust build.
GIT: str = _native.GIT
#: Whether this build has the MuJoCo plant.
MUJOCO: bool = _native.MUJOCO


def presets() -> "list[str]":
    """The scenario presets' names."""
    return Scenario.presets()


__all__ = [
    "Scenario",
    "Vehicle",
    "Section",
    "run",
    "RunResult",
    "RunError",
    "schemes",
    "register_controller",
    "Sim",
    "Measurement",
    "Target",
    "presets",
    "sweep",
    "sweep_info",
    "load",
    "SweepResult",
    "GIT",
    "MUJOCO",
    "__version__",
]
