"""sosmc.VecEnv and sosmc.run(..., controller=...): the Python law's paths."""

from __future__ import annotations

import numpy as np
import pytest

import sosmc


def short(duration: float = 3.0, **changes: object) -> dict:
    sc = sosmc.paper()
    sc["duration"] = duration
    sc["record_every"] = 1
    sc.update(changes)
    return sc


def fly(env: sosmc.VecEnv, law: sosmc.Law):
    """Flies env (one vehicle) with law, returning the states at every step."""
    obs, info = env.reset()
    states = [env.states()[0].copy()]
    while True:
        u = np.array([law.update(info["t"], obs[0], info["reference"][0])])
        obs, _, term, trunc, info = env.step(u)
        if term[0]:
            break
        states.append(env.states()[0].copy())
        if trunc[0]:
            break
    return np.array(states)


def test_vecenv_shapes_and_first_observation():
    env = sosmc.VecEnv(3, short())
    obs, info = env.reset()
    assert obs.shape == (3, 12) and obs.dtype == np.float64
    assert info["reference"].shape == (3, 12) and info["t"] == 0.0
    np.testing.assert_array_equal(obs, np.zeros((3, 12)))
    hover = np.tile([1.0, 0, 0, 0], (3, 1))
    obs, reward, term, trunc, info = env.step(hover)
    assert reward.shape == (3,) and term.dtype == np.bool_ and trunc.dtype == np.bool_
    assert info["t"] == pytest.approx(env.dt) and env.t == info["t"]
    assert not term.any() and not trunc.any()


def test_vecenv_with_the_labs_law_is_sosmc_run_with_that_law_bit_for_bit():
    """The same law (sosmc.Law, sin/cos fresh from the state) through VecEnv
    and through sosmc.run(controller=...): the same states, bit for bit."""
    sc = short(3.0)
    via_env = fly(sosmc.VecEnv(1, sc), sosmc.Law(sc))
    r = sosmc.run(sc, controller=sosmc.Law(sc))
    assert not r.diverged
    assert via_env.shape == r.states.shape
    np.testing.assert_array_equal(via_env, r.states)


def test_vecenv_with_the_labs_law_matches_sosmc_run_to_1e_9():
    """Against the Rust run (whose law gets sin/cos chained from the previous
    step's, within 1.3e-15 of fresh ones): the same trajectory to 1e-9."""
    sc = short(5.0)
    via_env = fly(sosmc.VecEnv(1, sc), sosmc.Law(sc))
    r = sosmc.run(sc)
    assert via_env.shape == r.states.shape
    err = np.abs(via_env - r.states).max()
    assert err < 1e-9, err
    # And the comparison can fail: a different law does not match.
    other = short(5.0)
    other["controller"]["gains"]["boundary_layer"] = 0.3
    far = fly(sosmc.VecEnv(1, sc), sosmc.Law(other))
    assert np.abs(far - r.states).max() > 1e-6


def test_vecenv_noise_seeds_follow_the_scenario():
    sc = short(1.0)
    sc["noise"].update(seed=5, sigma_angle=0.01)
    env = sosmc.VecEnv(2, sc)
    obs, _ = env.reset()
    # Vehicle 0 draws from seed 5 (the scenario's), vehicle 1 from 6.
    assert not np.array_equal(obs[0], obs[1])
    first = obs.copy()
    obs, _ = env.reset(seed=5)
    np.testing.assert_array_equal(obs, first)
    obs, _ = env.reset(seed=6)
    np.testing.assert_array_equal(obs[0], first[1])
    np.testing.assert_array_equal(env.states(), np.zeros((2, 12)))


def test_vecenv_truncates_at_the_end_and_refuses_to_step_past_it():
    sc = short(0.01)
    env = sosmc.VecEnv(2, sc)
    env.reset()
    u = np.tile([sc["plant"]["m"] * sc["plant"]["g"], 0, 0, 0], (2, 1))
    for k in range(10):
        _, _, term, trunc, info = env.step(u)
        assert trunc.all() == (k == 9)
    assert not term.any()
    assert info["t"] == pytest.approx(0.01)
    assert [s["status"] for s in env.statuses()] == ["ended", "ended"]
    with pytest.raises(ValueError, match="call reset"):
        env.step(u)
    env.reset()
    env.step(u)


def test_vecenv_nan_row_stops_only_that_vehicle():
    env = sosmc.VecEnv(3, short())
    env.reset()
    u = np.tile([5.0, 0, 0, 0], (3, 1))
    u[1, 2] = np.nan
    _, reward, term, _, _ = env.step(u)
    assert list(term) == [False, True, False]
    st = env.statuses()[1]
    assert st["status"] == "diverged" and "u3 = NaN is not finite" in st["reason"], st
    assert reward[1] == 0.0
    # The stopped vehicle ignores its row; the flags stay.
    _, _, term, _, _ = env.step(u)
    assert list(term) == [False, True, False]


def test_vecenv_bad_input_is_refused_by_name():
    with pytest.raises(ValueError, match="at least 1"):
        sosmc.VecEnv(0)
    with pytest.raises(ValueError, match="more than the 10000000"):
        sosmc.VecEnv(10**9)
    with pytest.raises(TypeError, match="n: expected an int"):
        sosmc.VecEnv(2.5)
    with pytest.raises(ValueError, match="action"):
        sosmc.VecEnv(1, action="thrust")
    stage = short()
    stage["control_update"] = "stage"
    with pytest.raises(ValueError, match="control_update"):
        sosmc.VecEnv(1, stage)
    with pytest.raises(ValueError, match="plant.m"):
        sosmc.VecEnv(1, {"plant": {"m": -1.0}})
    env = sosmc.VecEnv(2, short())
    env.reset()
    with pytest.raises(ValueError, match=r"shape \(2, 3\), expected \(2, 4\)"):
        env.step(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(8))
    with pytest.raises(TypeError, match="dtype float32"):
        env.step(np.zeros((2, 4), dtype=np.float32))
    with pytest.raises(TypeError, match="cannot be read"):
        env.step([["a", "b", "c", "d"]] * 2)
    # A list of lists is read as float64.
    env.step([[5.0, 0, 0, 0]] * 2)


def test_vecenv_omega2_actions_are_the_mixers_inverse():
    sc = short(0.5)
    p = sc["plant"]
    hover_w2 = p["m"] * p["g"] / (4 * p["b"])
    a = sosmc.VecEnv(1, sc, action="omega2")
    b = sosmc.VecEnv(1, sc)
    a.reset()
    b.reset()
    for _ in range(100):
        oa = a.step(np.full((1, 4), hover_w2 * 1.01))[0]
        ob = b.step(np.array([[p["m"] * p["g"] * 1.01, 0, 0, 0]]))[0]
    np.testing.assert_allclose(oa, ob, atol=1e-12)
    assert oa[0, 10] > 0.0  # climbing


def test_vecenv_control_period_steps_whole_samples():
    sc = short(0.1)
    sc["mixer"]["control_period"] = 0.005
    env = sosmc.VecEnv(1, sc)
    assert env.control_dt == pytest.approx(0.005)
    env.reset()
    n = 0
    trunc = np.array([False])
    while not trunc[0]:
        _, _, _, trunc, info = env.step(np.array([[5.0, 0, 0, 0]]))
        n += 1
    assert n == 20 and info["t"] == pytest.approx(0.1)


class Hover:
    def __init__(self, thrust: float) -> None:
        self.thrust = thrust
        self.calls = 0
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1

    def update(self, t, state, reference):
        self.calls += 1
        assert state.shape == (12,) and reference.shape == (12,)
        return (self.thrust, 0.0, 0.0, 0.0)


def test_run_with_a_python_controller_has_the_runs_dict():
    sc = short(1.0)
    sc["reference"]["waypoints"] = [{"t": 0.0, "x": 0.0, "y": 0.0, "z": 0.0, "psi": 0.0}]
    p = sc["plant"]
    law = Hover(p["m"] * p["g"])
    r = sosmc.run(sc, controller=law, checksum=True)
    assert law.resets == 1 and law.calls == 1001
    assert not r.diverged and r.checksum is not None
    np.testing.assert_allclose(r.states, 0.0, atol=1e-12)
    np.testing.assert_array_equal(r.u[:, 0], p["m"] * p["g"])
    assert r.metrics["rmse"]["z"] < 1e-12


def test_run_with_the_labs_law_as_a_python_controller_matches_the_rust_run():
    sc = short(5.0)
    a = sosmc.run(sc, controller=sosmc.Law(sc))
    b = sosmc.run(sc)
    assert np.abs(a.states - b.states).max() < 1e-9
    for axis in ("x", "y", "z", "psi"):
        assert a.metrics["rmse"][axis] == pytest.approx(b.metrics["rmse"][axis], rel=1e-9, abs=1e-12)


def test_run_with_a_bad_controller_is_refused_by_name():
    with pytest.raises(TypeError, match="no method update"):
        sosmc.run(short(), controller=object())

    class Three:
        def update(self, t, x, r):
            return (1.0, 2.0, 3.0)

    with pytest.raises(ValueError, match="expected 4 numbers, got 3"):
        sosmc.run(short(), controller=Three())

    class Words:
        def update(self, t, x, r):
            return ("a", 0, 0, 0)

    with pytest.raises(TypeError, match=r"\[0\]: expected a number"):
        sosmc.run(short(), controller=Words())

    class Boom:
        calls = 0

        def update(self, t, x, r):
            Boom.calls += 1
            if Boom.calls == 50:
                raise KeyboardInterrupt
            return (5.0, 0, 0, 0)

    with pytest.raises(KeyboardInterrupt):
        sosmc.run(short(), controller=Boom())
    assert Boom.calls == 50, "the law is not called after it raised"


def test_vecenv_with_noise_and_the_labs_law_is_the_rust_run_bit_for_bit():
    """With noise the run hands its law sin/cos fresh from the measured state,
    as sosmc.Law computes them: VecEnv driven by it is sosmc.run itself, bit
    for bit (noise, wind, gust and the mixer's clamp included)."""
    sc = short(4.0)
    sc["noise"].update(seed=3, sigma_angle=0.002, sigma_position=0.002, sigma_rate=0.01)
    sc["disturbance"].update(wind_force=[0.3, -0.2, 0.0])
    sc["disturbance"]["gust"] = {"start": 1.0, "duration": 0.5, "force": [0.8, 0, 0], "torque": [0, 0.01, 0]}
    sc["mixer"].update(saturate=True, omega_sq_max=1.2)
    via_env = fly(sosmc.VecEnv(1, sc), sosmc.Law(sc))
    r = sosmc.run(sc)
    assert via_env.shape == r.states.shape
    np.testing.assert_array_equal(via_env, r.states)
    # Another seed is another run.
    other = fly(sosmc.VecEnv(1, sc, seed=4), sosmc.Law(sc))
    assert not np.array_equal(other, r.states)


def test_a_signal_stops_a_run_whose_law_runs_no_python_code():
    """The law here is native (no bytecode, so the interpreter never looks at
    signals by itself): the run's own periodic check raises the handler's
    KeyboardInterrupt, as Ctrl-C would."""
    import signal

    def handler(signum, frame):
        raise KeyboardInterrupt

    sc = short(500.0)
    sc["record_every"] = 100
    law = sosmc._sosmc.Law(None)
    old = signal.signal(signal.SIGALRM, handler)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.01)
        with pytest.raises(KeyboardInterrupt):
            sosmc.run(sc, controller=law)
        # Stopped by the run's check, not after it: the law was not asked again.
        assert 0 < law.calls < 500_001, law.calls
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def test_vecenv_threads_give_the_same_bits():
    """Split over threads (chunks of at least 512), every vehicle steps as it
    does alone: noise per vehicle, a NaN row in the second chunk."""
    sc = short(0.2)
    sc["noise"].update(seed=2, sigma_angle=0.003, sigma_position=0.003)
    n = 1100
    envs = [sosmc.VecEnv(n, sc, threads=t) for t in (1, 2, 0)]
    outs = [e.reset()[0] for e in envs]
    for o in outs[1:]:
        np.testing.assert_array_equal(o, outs[0])
    law = np.zeros((n, 4))
    for k in range(50):
        law[:, 0] = 10.8 - 1.5 * outs[0][:, 11]
        if k == 10:
            law[900, 1] = np.nan
        res = [e.step(law) for e in envs]
        for r in res[1:]:
            for a, b in zip(r[:4], res[0][:4]):
                np.testing.assert_array_equal(a, b)
        outs = [r[0] for r in res]
    assert res[0][2][900] and res[1][2][900]
    with pytest.raises(ValueError, match="threads"):
        sosmc.VecEnv(2, threads=-1)


def test_vecenv_gymnasium_spaces():
    """With gymnasium: Boxes of the shapes and dtype the arrays have, and an
    observation and a sampled action that they contain."""
    gym = pytest.importorskip("gymnasium")
    env = sosmc.VecEnv(3, short())
    assert isinstance(env.single_observation_space, gym.spaces.Box)
    assert env.single_observation_space.shape == (12,)
    assert env.single_action_space.shape == (4,)
    assert env.observation_space.shape == (3, 12) == env.observation_shape
    assert env.action_space.shape == (3, 4) == env.action_shape
    assert env.observation_space.dtype == np.float64 and env.action_space.dtype == np.float64
    obs, _ = env.reset()
    assert env.observation_space.contains(obs)
    u = env.action_space.sample()
    assert u.shape == (3, 4) and u.dtype == np.float64
    obs, *_ = env.step(np.tile([1.0, 0, 0, 0], (3, 1)))
    assert env.observation_space.contains(obs)
    assert env.single_observation_space.contains(obs[0])


def test_vecenv_spaces_without_gymnasium_say_so(monkeypatch):
    """Without gymnasium VecEnv works, and its spaces raise AttributeError
    naming the package (so hasattr is False)."""
    import sys

    for name in [m for m in sys.modules if m == "gymnasium" or m.startswith("gymnasium.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "gymnasium", None)
    env = sosmc.VecEnv(2, short())
    obs, _ = env.reset()
    assert obs.shape == (2, 12)
    for attr in ("single_observation_space", "single_action_space", "observation_space", "action_space"):
        assert not hasattr(env, attr)
        with pytest.raises(AttributeError, match="gymnasium"):
            getattr(env, attr)
