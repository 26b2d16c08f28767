"""Gymnasium environments of the tracking task: ``gymnasium.make("ftauv/Tracking-v0")``.

``import ftauv.gym`` registers ``ftauv/Tracking-v0`` (:class:`TrackingEnv`), an episode of a
scenario's closed loop stepped by :class:`ftauv.Sim` (the toolkit's own loop: sensors or the
navigation filter, limits, thrusters, current and disturbance as in a run), one control period a
step. Needs ``gymnasium`` (``pip install 'ftauv[gym]'``).

- **Observation** (24 float32, body frame unless said): the position error ``R^T (r - r_d)``
  (m), the velocity error ``v - v_d`` (m/s), the attitude error ``s e_eps`` (``e_q = q_d_bar
  (x) q``, (28), ``s`` the sign of ``e_eta``: the shorter way round), the rate error
  ``omega - omega_d`` (rad/s), the measured ``v`` (m/s) and ``omega`` (rad/s), and the
  reference's look-ahead, its velocity ``R^T r_d_dot`` (m/s) and acceleration ``R^T r_d_ddot``
  (m/s^2). All from what the scheme measures (``y``), not the true state.
- **Action** (6 float32 in ``[-1, 1]``): the normalised wrench, force ``a[:3] x`` the force limit
  (N) and moment ``a[3:] x`` the moment limit (N m) per axis; the scenario needs both limits.
- **Reward** per step: ``-(|r - r_d| + w_att |e_eps| + w_act |a|^2 / 6)``, from the plant's
  true state (``info["state"]``: the position error in m, the attitude error's vector part of
  the true attitude), ``w_att = 1``, ``w_act = 0.01`` by default.
- **Termination**: the run failed (diverged: ``info["error"]``) or ``|r - r_d| > max_error_m``
  (default 50 m). **Truncation**: the scenario's duration (``info["truncated"]``).
- **Randomisation**: with ``sweep=SPEC`` each reset flies a draw of that sweep's distributions
  (parameters, initial state, disturbance, noise, current), its id drawn from the environment's
  ``np_random`` and given in ``info["draw_id"]`` with its values in ``info["draw"]``; without, the
  scenario itself, the sensors' noise seed drawn from ``np_random``. The same ``seed`` gives the
  same episode.
- ``render_mode``: none yet (the MuJoCo off-screen renderer is the command line's
  ``ftauv render`` of a written run: ``env.unwrapped.sim.write(dir)`` after an episode).
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("ftauv.gym needs gymnasium: pip install 'ftauv[gym]'") from e

from ._objects import PathLike, Scenario
from ._sim import Sim
from ._sweep import sweep_info

#: The observation's length.
OBS = 24


def default_scenario(control_hz: float = 100.0, duration_s: float = 30.0) -> Scenario:
    """The paper's scenario (Sec. V-A: its helix, Kambara, 3 % parameter error) at the feasible
    1000 N force limit, sampled at ``control_hz`` (implicit law for the built-in schemes'
    comparison), ``duration_s`` long."""
    s = Scenario.preset("paper")
    s.duration_s = duration_s
    s["limits.force_n"] = 1000.0
    s["control"] = {"mode": "sampled", "rate_hz": control_hz, "discretization": "implicit"}
    return s


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a (x) b`` of quaternions ``[eta, eps]`` (Fossen's convention, as the crate's)."""
    ea, va, eb, vb = a[0], a[1:], b[0], b[1:]
    return np.concatenate([[ea * eb - va @ vb], ea * vb + eb * va + np.cross(va, vb)])


class TrackingEnv(gymnasium.Env):
    """The tracking task (module text)."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        scenario: Optional[Scenario] = None,
        plant: str = "analytic",
        model: Optional[PathLike] = None,
        sweep: Optional[PathLike] = None,
        w_att: float = 1.0,
        w_act: float = 0.01,
        max_error_m: float = 50.0,
        render_mode: Optional[str] = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment renders nothing yet (write the run and use ftauv render)")
        if sweep is not None:
            if scenario is not None:
                raise ValueError("give a scenario or a sweep (whose base scenario the draws start from), not both")
            self.sim = Sim.from_sweep(sweep)
            self._draws: Optional[int] = int(sweep_info(sweep)["draws"])
        else:
            self.sim = Sim(scenario if scenario is not None else default_scenario(), plant=plant, model=model)
            self._draws = None
        f, m = self.sim.limits
        if f is None or m is None:
            raise ValueError("the action is normalised by the force and moment limits: the scenario needs both ([limits] force_n, moment_nm)")
        self._scale = np.array([f] * 3 + [m] * 3, dtype=float)
        self.w_att, self.w_act, self.max_error_m = float(w_att), float(w_act), float(max_error_m)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(OBS,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)
        self._last = np.zeros(OBS, dtype=np.float32)
        self.render_mode = None

    @staticmethod
    def observe(obs: Dict[str, Any]) -> np.ndarray:
        """The observation vector of a :class:`ftauv.Sim` observation (module text)."""
        y, g = obs["y"], obs["target"]
        rt = g.rot.T
        s = -1.0 if g.e_q[0] < 0.0 else 1.0
        return np.concatenate(
            [rt @ (y.r - g.r_d), y.v - g.v_d, s * g.e_q[1:], y.w - g.omega_d, y.v, y.w, g.v_d, rt @ g.r_d_ddot]
        ).astype(np.float32)

    def reward(self, action: np.ndarray, obs: Dict[str, Any], info: Dict[str, Any]) -> float:
        """The reward of ``action`` given the step's ``(obs, info)`` (module text)."""
        x, g = info["state"], obs["target"]  # the Sim's info: a Measurement
        q_d_bar = np.concatenate([[g.q_d[0]], -g.q_d[1:]])
        e_eps = _quat_mul(q_d_bar, x.q)[1:]
        terms = {"e_r": float(info["e_r"]), "e_eps": float(np.linalg.norm(e_eps)), "effort": float(action @ action) / 6.0}
        info["reward_terms"] = terms
        return -(terms["e_r"] + self.w_att * terms["e_eps"] + self.w_act * terms["effort"])

    @staticmethod
    def _info(info: Dict[str, Any]) -> Dict[str, Any]:
        """``info`` with the true state as a dict of arrays (comparable, as gymnasium's checks
        compare infos)."""
        x = info.get("state")
        return {**info, "state": None if x is None else {"r": x.r, "q": x.q, "v": x.v, "w": x.w}}

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        if self._draws is not None:
            draw = int(self.np_random.integers(self._draws))
            obs, info = self.sim.reset(draw=draw)
            info["draw_id"] = draw
        else:
            obs, info = self.sim.reset(seed=int(self.np_random.integers(2**63)))
        self._last = self.observe(obs)
        return self._last, self._info(info)

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        a = np.asarray(action, dtype=float)
        if a.shape != (6,) or not np.all(np.isfinite(a)):
            raise ValueError(f"the action must be 6 finite numbers in [-1, 1], got {np.asarray(action).tolist()}")
        a = np.clip(a, -1.0, 1.0)
        obs, info = self.sim.step(a * self._scale)
        if info["terminated"]:  # the run failed: no new observation; the last one stands
            return self._last, -self.max_error_m, True, False, self._info(info)
        self._last = self.observe(obs)
        r = self.reward(a, obs, info)
        lost = info["e_r"] > self.max_error_m
        if lost:
            self.sim.close()
        return self._last, r, bool(lost), bool(info["truncated"]) and not lost, self._info(info)

    def close(self) -> None:
        self.sim.close()


gymnasium.register(id="ftauv/Tracking-v0", entry_point="ftauv.gym:TrackingEnv")

__all__ = ["TrackingEnv", "default_scenario", "OBS"]
