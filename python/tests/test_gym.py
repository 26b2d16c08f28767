"""`ftauv.gym`: the tracking environment passes gymnasium's checker, its reward is the stated
formula of the true state, an episode is reproducible from its seed, and a sweep's draws
randomise it."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import ftauv  # noqa: E402
from conftest import small_sweep  # noqa: E402
import ftauv.gym as fg  # noqa: E402


def short(duration=2.0, preset="paper"):
    s = fg.default_scenario(control_hz=100.0, duration_s=duration)
    if preset != "paper":
        base = ftauv.Scenario.preset(preset)
        s["sensors"] = base["sensors"]
    return s


@pytest.mark.filterwarnings("ignore:.*Box observation space m")  # the errors are unbounded, as they are
def test_the_environment_passes_gymnasiums_checker():
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make("ftauv/Tracking-v0", scenario=short())
    check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (fg.OBS,) and env.action_space.shape == (6,)


def test_an_episode_truncates_at_the_duration_and_its_reward_is_the_formula():
    env = fg.TrackingEnv(scenario=short(duration=1.0), w_att=2.0, w_act=0.5)
    obs, info = env.reset(seed=1)
    rng = np.random.default_rng(0)
    n, done = 0, False
    while not done:
        a = rng.uniform(-0.2, 0.2, 6).astype(np.float32)
        obs, r, term, trunc, info = env.step(a)
        n += 1
        done = term or trunc
        # the module text's formula, from the true state and the reference at the step
        x, q_d = info["state"], info["q_d"]
        e_r = np.linalg.norm(x["r"] - info["r_d"])
        conj = np.concatenate([[q_d[0]], -q_d[1:]])
        q = x["q"]
        e_eps = conj[0] * q[1:] + q[0] * conj[1:] + np.cross(conj[1:], q[1:])
        a64 = a.astype(float)
        assert r == pytest.approx(-(e_r + 2.0 * np.linalg.norm(e_eps) + 0.5 * float(a64 @ a64) / 6.0), rel=1e-12)
        assert info["reward_terms"]["e_r"] == pytest.approx(e_r, rel=1e-15)
        # the observation's position error is the measured one in the body frame (ideal sensors:
        # the true one), as long as the true error
        assert np.linalg.norm(obs[:3]) == pytest.approx(e_r, rel=1e-5)
    assert n == 100 and trunc and not term


def test_the_same_seed_gives_the_same_episode():
    def episode(seed):
        env = fg.TrackingEnv(scenario=short(duration=1.0, preset="paper-realistic"))
        out = [env.reset(seed=seed)[0]]
        for k in range(50):
            out.append(env.step(np.full(6, 0.1 * np.sin(k), dtype=np.float32))[0])
        return np.array(out)

    assert np.array_equal(episode(7), episode(7))
    assert not np.array_equal(episode(7), episode(8))  # the sensors' noise differs


SWEEP = small_sweep("gym-sweep", '"pid"', draws=16, seed=2, duration_s=0.5, control=100.0, position_m=1.0)


def test_a_sweep_randomises_the_episodes_reproducibly(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text(SWEEP)
    env = gymnasium.make("ftauv/Tracking-v0", sweep=str(spec))
    ids = [env.reset(seed=s)[1]["draw_id"] for s in range(6)]
    assert ids == [env.reset(seed=s)[1]["draw_id"] for s in range(6)]
    assert len(set(ids)) > 1 and all(0 <= i < 16 for i in ids)
    obs, info = env.reset(seed=0)
    drawn, values = ftauv._native.sweep_draw(str(spec), info["draw_id"])
    assert info["draw"] == dict(values)
    assert np.array_equal(info["state"]["r"], np.asarray(ftauv.Scenario(drawn)["initial.r"]))


def test_bad_set_ups_and_actions_are_refused():
    with pytest.raises(ValueError, match="renders nothing"):
        fg.TrackingEnv(render_mode="rgb_array")
    with pytest.raises(ValueError, match="not both"):
        fg.TrackingEnv(scenario=short(), sweep="sweeps/paper-robustness.toml")
    env = fg.TrackingEnv(scenario=short())
    env.reset(seed=0)
    with pytest.raises(ValueError, match="6 finite numbers"):
        env.step(np.zeros(5))
    with pytest.raises(ValueError, match="6 finite numbers"):
        env.step([np.nan] * 6)
