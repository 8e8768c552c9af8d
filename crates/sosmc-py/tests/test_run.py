"""One run from Python: the same numbers as the CLI, the documented arrays."""

from __future__ import annotations

import csv
import io
import json
import pathlib

import numpy as np
import pytest

import sosmc
from conftest import ROOT, run_cli


def test_the_paper_run_equals_the_cli_checksum(cli):
    want = json.loads(run_cli(cli, "run", "--json", "--checksum"))["checksum"]
    assert sosmc.run(sosmc.paper(), checksum=True).checksum == want
    assert sosmc.run(None, checksum=True).checksum == want
    assert sosmc.run(str(ROOT / "assets" / "scenarios" / "paper.json"), checksum=True).checksum == want


def test_a_preset_put_in_the_scenario_is_the_clis_preset(cli):
    want = json.loads(run_cli(cli, "run", "--json", "--checksum", "--preset", "s33"))
    sc = sosmc.paper()
    sc["controller"]["placement"]["x_theta"] = sosmc.preset("s33")
    sc["controller"]["placement"]["y_phi"] = None
    r = sosmc.run(sc, checksum=True)
    assert r.checksum == want["checksum"]
    assert r.metrics == want["metrics"]
    assert r.outcome == want["outcome"]
    assert sosmc.preset("s33") == {"coefficients": {"p2": 5.0, "p1": 12.0, "p0": 5.0}}


def test_metrics_have_the_keys_of_run_json(cli):
    want = json.loads(run_cli(cli, "run", "--json"))
    r = sosmc.run()
    assert r.metrics == want["metrics"]
    assert not r.diverged and r.outcome == {"status": "completed"}
    assert r.steps == want["steps"] == 50_000


def test_arrays_have_the_documented_shapes_and_columns(cli, tmp_path):
    r = sosmc.run()
    n = len(r)
    assert n == 5001
    assert r.t.shape == (n,)
    assert r.states.shape == (n, 12)
    for a in [r.u, r.surfaces, r.reference, r.omega_sq, r.u_applied]:
        assert a.shape == (n, 4)
    assert r.coefficients.shape == (n, 8)
    assert r.state_names == sosmc.STATE_NAMES == ["phi", "dphi", "theta", "dtheta", "psi", "dpsi", "x", "dx", "y", "dy", "z", "dz"]
    assert r.u_names == ["u1", "u2", "u3", "u4"]
    assert r.surface_names == ["s1", "s2", "s3", "s4"]
    assert r.reference_names == ["x_ref", "y_ref", "z_ref", "psi_ref"]
    # Every column equals the CLI's trajectory CSV, bit for bit (shortest round-trip text).
    path = tmp_path / "traj.csv"
    run_cli(cli, "run", "--csv", str(path))
    rows = list(csv.reader(io.StringIO(path.read_text())))
    assert rows[0] == sosmc.CSV_COLUMNS == list(r.columns())
    table = np.array(rows[1:], dtype=float)
    assert table.shape == (n, len(sosmc.CSV_COLUMNS))
    for j, name in enumerate(rows[0]):
        np.testing.assert_array_equal(r.column(name), table[:, j], err_msg=name)
    np.testing.assert_array_equal(r.states[:, 6], r.column("x"))
    assert r.t[0] == 0.0 and r.t[-1] == 50.0


def test_arrays_are_read_only_views_that_outlive_the_result():
    r = sosmc.run()
    x = r.states
    assert not x.flags.writeable
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    last = float(x[-1, 6])
    del r
    import gc

    gc.collect()
    assert float(x[-1, 6]) == last  # the array keeps the samples alive
    y = x.copy()
    y[0, 0] = 1.0


def test_a_diverged_run_is_a_result_not_an_exception():
    sc = sosmc.paper()
    sc["limits"]["max_translation"] = 0.3
    r = sosmc.run(sc)
    assert r.diverged
    assert r.outcome["status"] == "diverged"
    assert "exceeds 0.3" in r.outcome["reason"]
    assert 0 < r.outcome["t"] < 50
    assert len(r) > 0 and r.t[-1] <= r.outcome["t"] + 1e-9


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda s: s["plant"].__setitem__("m", -1.0), "plant.m"),
        (lambda s: s.__setitem__("dt", "fast"), "dt"),
        (lambda s: s["controller"].__setitem__("gainz", {}), "controller"),
        (lambda s: s["reference"].__setitem__("waypoints", []), "reference.waypoints"),
        (lambda s: s["plant"].__setitem__("jx", float("nan")), "plant.jx"),
    ],
)
def test_a_bad_scenario_raises_value_error_naming_the_field(change, field):
    sc = sosmc.paper()
    change(sc)
    with pytest.raises(ValueError) as e:
        sosmc.run(sc)
    assert str(e.value).startswith(field), str(e.value)


def test_load_names_the_field_and_line_of_the_file(tmp_path):
    text = (ROOT / "assets" / "scenarios" / "paper.json").read_text()
    assert sosmc.load(text) == sosmc.load(ROOT / "assets" / "scenarios" / "paper.json")
    assert sosmc.load(text)["name"] == "paper"
    bad = text.replace('"m": 1.1', '"m": "heavy"', 1)
    line = next(i + 1 for i, l in enumerate(bad.splitlines()) if '"heavy"' in l)
    p = tmp_path / "bad.json"
    p.write_text(bad)
    with pytest.raises(ValueError) as e:
        sosmc.load(p)
    msg = str(e.value)
    assert f"scenario file `{p}`: plant.m:" in msg and f"line {line}," in msg, msg
    with pytest.raises(ValueError, match="cannot read scenario file"):
        sosmc.load(tmp_path / "missing.json")
    # A partial file gets every other field from the defaults.
    full = sosmc.load('{"dt": 0.002}')
    assert full["dt"] == 0.002 and full["plant"] == sosmc.paper()["plant"]


def test_presets_and_bad_preset_names():
    assert sosmc.presets() == ["reference", "table1", "s33", "eq19", "eq19-complex"]
    assert sosmc.preset("eq19") == {"real_poles": [-2.2, -2.2, -0.5]}
    with pytest.raises(ValueError, match="unknown preset `nope`"):
        sosmc.preset("nope")


def test_realised_poles_are_those_of_sosmc_poles(cli):
    want = json.loads(run_cli(cli, "poles", "--json"))
    got = sosmc.realised_poles()
    assert got["at_equilibrium"] == want["at_equilibrium"]
    assert got["stable"] and got["poles"].dtype == complex
    assert [m["name"] for m in got["modes"]] == [m["mode"] for m in want["realised"]]
    for m, w in zip(got["modes"], want["realised"]):
        np.testing.assert_allclose(m["poles"].real, [p["re"] for p in w["poles"]], atol=1e-9)
        np.testing.assert_allclose(np.abs(m["poles"].imag), [abs(p["im"]) for p in w["poles"]], atol=1e-9)
    np.testing.assert_allclose(got["designed"]["x_theta"], [-2, -2, -2])
    with pytest.raises(ValueError, match="pose"):
        sosmc.realised_poles(None, pose=[0, 0, 1])


def test_example_script_draws_or_says_why_not(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "xy.png"
    p = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "python" / "paper_xy.py"), str(out)], capture_output=True, text=True
    )
    assert p.returncode == 0, p.stderr
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib is not installed" in p.stdout and not out.exists()
    else:
        assert out.exists() and out.stat().st_size > 10_000


def test_a_run_on_sensors_returns_the_estimate_and_its_errors(cli):
    want = json.loads(run_cli(cli, "run", "--json", "--checksum", "--estimator", "kalman"))
    sc = sosmc.paper()
    sc["sensors"] = {}
    r = sosmc.run(sc, checksum=True)
    assert r.checksum == want["checksum"]
    assert r.estimation == want["estimation"]
    assert r.estimated is not None and r.estimated.shape == (len(r), 12)
    # The estimate follows the state: within centimetres in position.
    err = np.abs(r.estimated[:, 6] - r.states[:, 6])
    assert err.max() < 0.05 and err.mean() > 0.0
    plain = sosmc.run()
    assert plain.estimated is None and plain.estimation is None
    # The keyword is --estimator: the same run, and "ideal" removes the section.
    assert sosmc.run(estimator="kalman", checksum=True).checksum == want["checksum"]
    assert sosmc.run(sc, estimator="ideal", checksum=True).checksum == sosmc.run(checksum=True).checksum
    with pytest.raises(ValueError, match="estimator"):
        sosmc.run(estimator="ekf")
