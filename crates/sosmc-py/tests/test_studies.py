"""Batches, Monte Carlo studies and sweeps: the CLI's rows, shards that add up."""

from __future__ import annotations

import csv
import io
import json
import math
import os
import pickle

import numpy as np
import pytest

import sosmc
from conftest import run_cli

MC = dict(runs=3, spread=20, seed=7, presets=["reference", "s33"], wind=0.5)
MC_FLAGS = ["--runs", "3", "--spread", "20", "--seed", "7", "--preset", "reference", "--preset", "s33", "--wind", "0.5"]
SWEEP = dict(x="real=-0.5:-2:3", y="re=-2.2:-3:2", hold={"im": 2.2})
SWEEP_FLAGS = ["--x", "real=-0.5:-2:3", "--y", "re=-2.2:-3:2", "--hold", "im=2.2"]


def cli_csv(cli, tmp_path, *args):
    p = tmp_path / "out.csv"
    run_cli(cli, *args, "--csv", str(p))
    return p.read_text()


def rows_of_csv(text):
    return list(csv.DictReader(io.StringIO(text)))


def same_rows(study, text):
    """The study's row dicts are the CSV's rows, column for column."""
    want = rows_of_csv(text)
    assert len(want) == len(study.rows)
    for r, w in zip(study.rows, want):
        assert list(r) == list(w)
        for k, v in r.items():
            if v is None:
                assert w[k] == "", k
            elif v == "never":
                assert w[k] == "inf", k
            elif isinstance(v, float):
                assert float(w[k]) == v or (math.isnan(v) and w[k].lower() == "nan"), k
            else:
                assert str(v) == w[k], k


def test_montecarlo_rows_equal_the_clis_csv(cli, tmp_path):
    st = sosmc.montecarlo(**MC)
    text = cli_csv(cli, tmp_path, "montecarlo", *MC_FLAGS)
    assert st.to_csv() == text
    same_rows(st, text)
    assert st.kind == "montecarlo" and len(st) == 6
    assert [g["group"] for g in st.summary] == ["reference", "s33"]
    g = st.group("s33")
    assert g["runs"] == 3 and g["metrics"]["rmse.x"]["n"] + g["diverged"] <= 3
    cols = st.columns()
    assert cols["run"].tolist() == list(range(6))
    assert cols["rmse.x"].dtype == float and cols["m"].shape == (6,)


def test_montecarlo_json_equals_the_clis(cli, tmp_path):
    p = tmp_path / "out.json"
    run_cli(cli, "montecarlo", *MC_FLAGS, "--json", str(p))
    st = sosmc.montecarlo(**MC)
    assert st.to_json() == p.read_text()
    assert st.summary == json.loads(p.read_text())["summary"]


def test_sweep_rows_equal_the_clis_csv(cli, tmp_path):
    st = sosmc.sweep(**SWEEP)
    text = cli_csv(cli, tmp_path, "sweep", *SWEEP_FLAGS)
    assert st.to_csv() == text
    same_rows(st, text)
    g = st.grid("rmse.x")
    assert g.shape == (2, 3)
    assert sosmc.sweep(x=("real", -0.5, -2, 3), y=["re=-2.2:-3:2"][0], hold=["im=2.2"]) == st


def test_shards_add_up_to_the_whole(cli, tmp_path):
    whole = sosmc.montecarlo(**MC)
    parts = [sosmc.montecarlo(**MC, shard=(i, 4)).part for i in (3, 1, 4, 2)]
    assert sosmc._sosmc.merge(parts) == whole.part
    text = cli_csv(cli, tmp_path, "montecarlo", *MC_FLAGS, "--shard", "2/4")
    assert sosmc.montecarlo(**MC, shard=(2, 4)).to_csv() == text
    with pytest.raises(ValueError, match="missing part: shard 2/4"):
        sosmc._sosmc.merge(parts[:3])


TEXT_COLUMNS = ("group", "status", "reason")


def assert_pandas_reads_it_typed(path, st):
    """``pandas.read_csv(path)`` as a new user calls it: the study's columns, in
    order, one row per run, every number column numeric with the values of
    ``st.columns()`` (inf for a step that never settled, NaN for nothing), the
    text columns as text."""
    pd = pytest.importorskip("pandas")
    df = pd.read_csv(path)
    want = st.columns()
    assert list(df.columns) == list(want)
    assert len(df) == len(st)
    for k, w in want.items():
        got = df[k]
        if k in TEXT_COLUMNS:
            # An all-empty text column (no run gave a reason) is pandas' empty column: all NaN.
            text = ["" if pd.isna(x) else str(x) for x in got]
            assert text == [str(x) for x in w], k
            if any(text):
                assert pd.api.types.is_string_dtype(got.dtype), (k, got.dtype)
        else:
            assert pd.api.types.is_numeric_dtype(got.dtype), (k, got.dtype)
            np.testing.assert_array_equal(got.to_numpy(dtype=float), w.astype(float), err_msg=k)


def test_study_csvs_load_with_pandas_as_they_are(cli, tmp_path):
    # Monte Carlo (its settling times hold steps that never settled), sweep, a shard part.
    for name, study, flags in [
        ("mc", sosmc.montecarlo(**MC), ["montecarlo", *MC_FLAGS]),
        ("sweep", sosmc.sweep(**SWEEP), ["sweep", *SWEEP_FLAGS]),
        ("shard", sosmc.montecarlo(**MC, shard=(2, 3)), ["montecarlo", *MC_FLAGS, "--shard", "2/3"]),
    ]:
        p = tmp_path / f"{name}.csv"
        run_cli(cli, *flags, "--csv", str(p))
        assert_pandas_reads_it_typed(p, study)
        side = json.loads((tmp_path / f"{name}.csv.json").read_text())
        assert side["batch"] == study.header
    assert "inf" in (tmp_path / "mc.csv").read_text()
    # A batch with a refused patch (its reason is text), written from Python.
    st = sosmc.batch(patches=[{"preset": "s33"}, {"plant": {"m": -1}}])
    p = tmp_path / "batch.csv"
    st.write_csv(p)
    assert p.read_text() == st.to_csv()
    assert (tmp_path / "batch.csv.json").read_text() == st.csv_sidecar()
    assert_pandas_reads_it_typed(p, st)


def test_python_parts_merge_with_the_cli(cli, tmp_path):
    whole = tmp_path / "whole.csv"
    run_cli(cli, "montecarlo", *MC_FLAGS, "--csv", str(whole))
    parts = []
    for i in (1, 2):
        p = tmp_path / f"part{i}.csv"
        sosmc.montecarlo(**MC, shard=(i, 2)).write_csv(p)
        parts.append(str(p))
    merged = tmp_path / "merged.csv"
    run_cli(cli, "merge", "-o", str(merged), *parts)
    assert merged.read_text() == whole.read_text()
    assert (tmp_path / "merged.csv.json").read_text() == (tmp_path / "whole.csv.json").read_text()


def test_parts_and_specs_pickle_exactly():
    spec = sosmc.montecarlo_spec(**MC)
    spec2 = pickle.loads(pickle.dumps(spec))
    assert len(spec2) == len(spec) and spec2.fingerprint == spec.fingerprint
    part = spec.run()
    assert pickle.loads(pickle.dumps(part)) == part
    assert spec2.run() == part
    one = sosmc.run(spec.scenario(1))
    assert one.metrics["rmse"]["x"] == part.rows()[1]["rmse.x"]


def test_batch_of_scenarios_and_of_patches(cli, tmp_path):
    a, b = sosmc.paper(), sosmc.paper()
    b["controller"]["placement"]["x_theta"] = sosmc.preset("s33")
    st = sosmc.batch({"a": a, "b": b})
    assert [r["group"] for r in st.rows] == ["a", "b"]
    assert st.rows[1]["rmse.x"] == sosmc.run(b).metrics["rmse"]["x"]
    assert [r["group"] for r in sosmc.batch([a, b]).rows] == ["scenario 1", "scenario 2"]
    patches = [{"preset": "s33"}, {"name": "heavy", "patch": {"plant": {"m": -1}}}]
    p = tmp_path / "patches.json"
    p.write_text(json.dumps(patches))
    st = sosmc.batch(patches=patches)
    assert st.to_csv() == cli_csv(cli, tmp_path, "batch", "--patches", str(p))
    assert [r["status"] for r in st.rows] == ["ok", "invalid"]
    assert st.rows[1]["reason"].startswith("plant.m")


def test_bad_study_arguments_raise_value_error_naming_them():
    bad = [
        (lambda: sosmc.montecarlo(runs=0), "runs"),
        (lambda: sosmc.montecarlo(spread=95), "spread"),
        (lambda: sosmc.montecarlo(wind=-1), "wind"),
        (lambda: sosmc.montecarlo(presets=["nope"]), "presets: unknown preset `nope`"),
        (lambda: sosmc.montecarlo(controllers=["lqr"]), "controllers: unknown controller kind `lqr`"),
        (lambda: sosmc.montecarlo(presets=["s33", "s33"]), "`s33` is given twice"),
        (lambda: sosmc.montecarlo(dt=1e-9), "scenario after keyword arguments: "),
        (lambda: sosmc.montecarlo(shard=(3, 2)), "shard: "),
        (lambda: sosmc.sweep(x="real=1:2", y="re=-2:-3:2"), "x: "),
        (lambda: sosmc.sweep(x="real=-1:-2:2", y="real=-2:-3:2"), "y: `real` is on both axes"),
        (lambda: sosmc.sweep(x="real=-1:-2:2", y="re=-2:-3:2", hold={"re": 1}), "hold: "),
        (lambda: sosmc.sweep(x="real=-1:-2:2", y="re=-2:-3:2", hold={"q": 1}), "hold: unknown axis `q`"),
        (lambda: sosmc.batch([{"plant": {"m": 0}}]), "scenarios[0] (`scenario 1`): plant.m"),
        (lambda: sosmc.batch(patches=[[1]]), "patches[0]"),
    ]
    for f, needle in bad:
        with pytest.raises(ValueError) as e:
            f()
        assert needle in str(e.value), (needle, str(e.value))


def test_numpy_columns_mark_never_and_absent():
    st = sosmc.batch(patches=[{}, {"plant": {"m": -1}}])
    c = st.columns()
    assert c["status"].tolist() == ["ok", "invalid"]
    assert np.isnan(c["rmse.x"][1]) and np.isfinite(c["rmse.x"][0])


def _cpu_seconds(pid):
    """The CPU time (user + system, every thread) process ``pid`` has used so far,
    from /proc; None where there is no /proc."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return None
    # Fields 14 and 15 (utime, stime) of proc(5), counted after the ")" closing the name.
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def test_ctrl_c_stops_a_study_with_keyboard_interrupt():
    """SIGINT in the middle of a long study raises KeyboardInterrupt out of it.

    Whatever this process inherited: started as a background job of a
    non-interactive shell (``scripts/test &``, as some CI runners start their
    jobs), SIGINT comes in *ignored*, and Python keeps ignoring it in a child,
    so the child restores the default handler before anything else. It waits
    on what the child has done, not on the clock: the child says when the study
    starts, and the signal goes once the study has used CPU time (load-proof:
    CPU time only grows while it runs). Stopping is told from finishing by the
    CPU the child used in all, against what its 100,000 runs would take (the
    cost of one run measured here). The child is killed in ``finally``,
    whatever happens."""
    import select
    import signal
    import subprocess
    import sys
    import time

    # The cost of one paper run here, CPU seconds (of this process: nothing else runs in it).
    c0 = time.process_time()
    for _ in range(3):
        sosmc.run(sosmc.paper())
    per_run = (time.process_time() - c0) / 3
    runs = 100_000

    code = (
        "import signal, sys, time\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "import sosmc\n"
        "try:\n"
        "    print('started', flush=True)\n"
        f"    sosmc.montecarlo(runs={runs})\n"
        "    print('finished', flush=True)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', time.process_time(), flush=True)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        # Guards against a hang only (generous: none of them is what is measured).
        ready, _, _ = select.select([p.stdout], [], [], 120)
        assert ready, "the child did not start its study within 120 s"
        assert p.stdout.readline().strip() == "started"
        base = _cpu_seconds(p.pid)
        if base is None:
            time.sleep(2.0)  # no /proc: let the study get under way
        else:
            deadline = time.monotonic() + 120
            while (_cpu_seconds(p.pid) or 0.0) - base < 0.5:
                assert p.poll() is None, "the child ended before it was interrupted"
                assert time.monotonic() < deadline, "the study used no CPU for 120 s"
                time.sleep(0.05)
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=300)
        words = out.split()
        assert words[:1] == ["interrupted"], out
        # It stopped: far less CPU than the study's runs would have taken.
        assert float(words[1]) < 0.1 * runs * per_run, (out, per_run)
    finally:
        if p.poll() is None:
            p.kill()
        p.wait()


def short_paper(duration=8.0):
    sc = sosmc.paper()
    sc["duration"] = duration
    return sc


def test_optimize_equals_the_clis_json_and_stays_inside_its_region(cli, tmp_path):
    sc = short_paper()
    path = tmp_path / "short.json"
    path.write_text(json.dumps(sc))
    got = sosmc.optimize(sc, max_evals=25, weights={"chattering": 0.002})
    want = json.loads(run_cli(cli, "optimize", "--scenario", str(path), "--max-evals", "25",
                              "--weights", "chattering=0.002", "--json"))
    for k in ("best", "presets", "evals", "runs", "cost", "region", "path"):
        assert got[k] == want[k], k
    assert got["cost"].endswith("+ peak_tilt.phi + peak_tilt.theta")
    reg = got["region"]
    for p in got["best"]["poles"]:
        assert p["re"] <= -reg["min_decay"]
        if p["im"] != 0:
            assert -p["re"] / math.hypot(p["re"], p["im"]) >= reg["min_zeta"] - 1e-12
    best = got["best"]["cost"]
    assert all(best <= v["cost"] for v in got["presets"].values() if v["inside_region"])


def test_optimize_refuses_bad_arguments_by_name():
    for kwargs, needle in [
        (dict(min_zeta=1.0), "min_zeta"),
        (dict(min_decay=10.0), "min_decay"),
        (dict(weights={"chattering": -1}), "weights"),
        (dict(weights={"rmse.x": 0, "rmse.y": 0, "chattering": 0, "tilt": 0}), "every term"),
        (dict(form="triangle"), "form"),
        (dict(start=["nope"]), "start"),
        (dict(cost="rmse.q"), "rmse.q"),
        (dict(max_evals=3), "max_evals"),
    ]:
        with pytest.raises(ValueError, match=needle):
            sosmc.optimize(short_paper(2.0), **kwargs)


def test_the_shape_question_equals_the_clis_json_with_its_constraints(cli, tmp_path):
    sc = short_paper(6.0)
    path = tmp_path / "short.json"
    path.write_text(json.dumps(sc))
    got = sosmc.optimize(sc, omega0=2.0, max_evals=15, max_tilt=0.06)
    want = json.loads(run_cli(cli, "optimize", "--scenario", str(path), "--omega0", "2", "--max-evals", "15",
                              "--max-tilt", "0.06", "--json"))
    assert got == want
    assert got["question"] == "optimum shape at fixed omega0"
    assert got["constraints"] == {"max_tilt": 0.06, "realisable": False, "settled": False}
    # Feasible: the best meets the bounds, no candidate that meets them is
    # cheaper, and some candidate breaks them (the bound is not idle).
    assert got["infeasible"] is False and not got["best"].get("breaches")
    met = [c["cost"] for c in got["candidates"] if not c.get("breaches")]
    assert met and all(got["best"]["cost"] <= c for c in met)
    assert any(c.get("breaches") for c in got["candidates"])


def test_the_shape_question_flags_an_impossible_bound_and_names_it(cli, tmp_path):
    sc = short_paper(6.0)
    path = tmp_path / "short.json"
    path.write_text(json.dumps(sc))
    got = sosmc.optimize(sc, omega0=2.0, max_evals=15, max_tilt=1e-4)
    want = json.loads(run_cli(cli, "optimize", "--scenario", str(path), "--omega0", "2", "--max-evals", "15",
                              "--max-tilt", "1e-4", "--json"))
    assert got == want
    assert got["infeasible"] is True
    assert {b["constraint"] for b in got["best"]["breaches"]} == {"max_tilt"}


def test_the_fastest_question_equals_the_clis_json_and_flags_an_impossible_bound(cli, tmp_path):
    sc = short_paper(6.0)
    path = tmp_path / "short.json"
    path.write_text(json.dumps(sc))
    for kwargs, flags in [
        (dict(max_tilt=0.1, realisable=True), ["--max-tilt", "0.1", "--realisable"]),
        (dict(max_tilt=1e-4), ["--max-tilt", "1e-4"]),
    ]:
        got = sosmc.optimize(sc, fastest=True, **kwargs)
        want = json.loads(run_cli(cli, "optimize", "--scenario", str(path), "--fastest", *flags, "--json"))
        assert got == want, kwargs
        assert got["question"] == "fastest design within the bounds"
        names = [s["name"] for s in got["shapes"]]
        assert got["answer"] in names
    # The last one: not even the slowest speed meets a 1e-4 rad tilt bound.
    assert got["infeasible"] is True and got["max_tilt"] == 1e-4
    assert all(s["omega0"] is None and "tilt" in s["why"] for s in got["shapes"])
    feasible = sosmc.optimize(sc, fastest=True, max_tilt=0.1)
    assert feasible["infeasible"] is False
    best = next(s for s in feasible["shapes"] if s["name"] == feasible["answer"])
    assert all(s["omega0"] is None or s["omega0"] <= best["omega0"] for s in feasible["shapes"])


def test_the_questions_refuse_bad_arguments_by_keyword():
    for kwargs, needle in [
        (dict(omega0=2.0, fastest=True), "fastest"),
        (dict(omega0=0.0), "omega0"),
        (dict(omega0=-1.0), "omega0"),
        (dict(omega0=float("nan")), "omega0"),
        (dict(fastest=True, max_tilt=0.0), "max_tilt"),
        (dict(omega0=2.0, max_tilt=-0.1), "max_tilt"),
        (dict(max_tilt=0.1), "max_tilt"),
        (dict(realisable=True), "realisable"),
        (dict(settled=True), "settled"),
        (dict(omega0=2.0, max_evals=3), "max_evals"),
    ]:
        with pytest.raises(ValueError, match=needle):
            sosmc.optimize(short_paper(2.0), **kwargs)
