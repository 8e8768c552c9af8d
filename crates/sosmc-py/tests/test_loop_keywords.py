"""The loop's keywords (control_rate, delay, motor_tau, sliding, a controller
kind by name): each flies what the CLI's flag flies, changes the result, and a
bad value raises ValueError naming the keyword."""

from __future__ import annotations

import json

import pytest

import sosmc
from conftest import run_cli

SHORT = {"duration": 4.0}


def _checksum(**kw):
    return sosmc.run(SHORT, checksum=True, **kw).checksum


@pytest.mark.parametrize(
    "kw, flags",
    [
        ({"control_rate": 250}, ["--control-rate", "250"]),
        ({"delay": 0.004}, ["--delay", "0.004"]),
        ({"motor_tau": 0.03}, ["--motor-tau", "0.03"]),
        ({"sliding": "implicit", "control_rate": 250}, ["--sliding", "implicit", "--control-rate", "250"]),
        ({"controller": "super-twisting"}, ["--controller", "super-twisting"]),
    ],
)
def test_each_keyword_is_its_flag_and_changes_the_run(cli, tmp_path, kw, flags):
    path = tmp_path / "short.json"
    path.write_text(json.dumps(SHORT))
    want = json.loads(run_cli(cli, "run", "--scenario", str(path), "--json", "--checksum", *flags))["checksum"]
    got = _checksum(**kw)
    assert got == want
    assert got != _checksum()


def test_a_keyword_keeps_the_motors_limits():
    sc = dict(SHORT, mixer={"motor": {"tau": 0.01, "slew": 400.0}})
    want = dict(SHORT, mixer={"motor": {"tau": 0.03, "slew": 400.0}})
    assert sosmc.run(sc, checksum=True, motor_tau=0.03).checksum == sosmc.run(want, checksum=True).checksum


def test_no_keyword_leaves_the_paper_run():
    assert sosmc.run(None, checksum=True).checksum == "05b3ecacbecadd85"


@pytest.mark.parametrize(
    "kw, words",
    [
        ({"control_rate": 0}, "control_rate: must be a rate > 0 Hz"),
        ({"control_rate": "fast"}, "control_rate: must be a rate > 0 Hz"),
        ({"control_rate": 300}, "control_rate=300: mixer.control_period"),
        ({"delay": -0.001}, "delay: must be a delay >= 0 s"),
        ({"delay": 100.0}, "delay=100.0: mixer.delay"),
        ({"motor_tau": float("nan")}, "motor_tau: must be a time constant > 0 s"),
        ({"sliding": "sideways"}, "sliding: must be one of explicit, implicit"),
        ({"controller": "lqr"}, "controller: unknown kind 'lqr'"),
    ],
)
def test_a_bad_value_raises_naming_the_keyword(kw, words):
    with pytest.raises(ValueError) as e:
        sosmc.run(SHORT, **kw)
    assert words in str(e.value)


def test_the_studies_take_the_keywords():
    plain = sosmc.sweep("delay=0:0.004:2", "control_rate=1000:250:2", scenario=SHORT)
    lagged = sosmc.sweep("delay=0:0.004:2", "control_rate=1000:250:2", scenario=SHORT, motor_tau=0.03)
    assert plain.params[-5:] == ["control_rate", "delay", "motor_tau", "fix_latency", "imu_noise"]
    assert list(lagged.columns()["motor_tau"]) == [0.03] * 4
    assert not (plain.grid("rmse.x") == lagged.grid("rmse.x")).any()
    mc = sosmc.montecarlo(runs=2, scenario=SHORT, motor_tau=0.03, motor_tau_spread=30)
    assert mc.params[-4:] == ["tau1", "tau2", "tau3", "tau4"]
    taus = mc.columns()["tau1"]
    assert all(0.021 <= t <= 0.039 for t in taus) and taus[0] != 0.03
    with pytest.raises(ValueError, match="motor_tau_spread: .*no mixer.motor"):
        sosmc.montecarlo(runs=2, scenario=SHORT, motor_tau_spread=30)
    with pytest.raises(ValueError, match="delay: must be a delay >= 0 s"):
        sosmc.montecarlo(runs=2, scenario=SHORT, delay=-1)


def test_the_monte_carlo_spreads_of_delay_and_sensor_noise():
    sc = dict(SHORT, sensors={})
    mc = sosmc.montecarlo(runs=3, scenario=sc, delay_spread=0.01, sensor_noise_spread=30)
    assert mc.params[-2:] == ["delay", "sensor_noise"]
    cols = mc.columns()
    assert all(0.0 <= d < 0.01 for d in cols["delay"])
    assert all(0.7 <= f <= 1.3 for f in cols["sensor_noise"])
    with pytest.raises(ValueError, match="sensor_noise_spread: .*no sensors"):
        sosmc.montecarlo(runs=2, scenario=SHORT, sensor_noise_spread=30)


def test_the_studies_take_the_estimator(cli, tmp_path):
    path = tmp_path / "short.json"
    path.write_text(json.dumps(SHORT))
    mc = sosmc.montecarlo(runs=2, scenario=SHORT, estimator="kalman", sensor_noise_spread=30)
    same = sosmc.montecarlo(runs=2, scenario=dict(SHORT, sensors={}), sensor_noise_spread=30)
    assert mc.columns()["rmse.x"].tolist() == same.columns()["rmse.x"].tolist()
    assert mc.columns()["rmse.x"].tolist() != sosmc.montecarlo(runs=2, scenario=SHORT).columns()["rmse.x"].tolist()
    out = tmp_path / "mc.csv"
    run_cli(cli, "montecarlo", "--runs", "2", "--scenario", str(path), "--estimator", "kalman",
            "--sensor-noise-spread", "30", "--csv", str(out))
    assert mc.to_csv() == out.read_text()
    sw = sosmc.sweep("fix_latency=0:0.02:2", "imu_noise=1:2:2", scenario=SHORT, estimator="kalman")
    assert sorted(set(sw.columns()["fix_latency"])) == [0.0, 0.02]
    with pytest.raises(ValueError, match="estimator: must be one of ideal, kalman"):
        sosmc.sweep("delay=0:0.004:2", "control_rate=1000:250:2", scenario=SHORT, estimator="ekf")



def test_the_monte_carlo_spread_of_the_control_rate():
    mc = sosmc.montecarlo(runs=4, scenario=SHORT, control_rate=250, control_rate_spread=60)
    assert mc.params[-1] == "control_period"
    periods = mc.columns()["control_period"]
    assert all(abs(p / 0.001 - round(p / 0.001)) < 1e-9 and 0.001 <= p <= 0.0065 for p in periods)
    with pytest.raises(ValueError, match="control_rate_spread: .*--control-rate"):
        sosmc.montecarlo(runs=2, scenario=SHORT, control_rate_spread=30)
