"""Speed and shape from Python: design(shape=, omega0=, preset=), shapes(),
speed_and_shape(); the same designs the CLI flies with --shape/--omega0."""

from __future__ import annotations

import json
import math

import pytest

import sosmc
from conftest import run_cli


def _fly(design):
    sc = sosmc.paper()
    sc["controller"]["placement"]["x_theta"] = design
    sc["controller"]["placement"]["y_phi"] = None
    return sosmc.run(sc, checksum=True)


def test_a_prototype_at_a_speed_is_its_polynomial():
    d = sosmc.design(shape="binomial", omega0=2)
    c = d["coefficients"]
    assert (c["p2"], c["p1"], c["p0"]) == pytest.approx((6.0, 12.0, 8.0), rel=1e-12)
    a2, a1 = 1.5, 2.0
    c = sosmc.design(shape={"a2": a2, "a1": a1}, omega0=3)["coefficients"]
    assert (c["p2"], c["p1"], c["p0"]) == pytest.approx((a2 * 3, a1 * 9, 27.0), rel=1e-12)


def test_a_preset_retimed_to_its_own_speed_is_the_preset_bit_for_bit():
    for name in sosmc.presets():
        own = sosmc.speed_and_shape(name)["omega0"]
        assert sosmc.design(preset=name, omega0=own) == sosmc.preset(name), name
        assert sosmc.design(preset=name) == sosmc.preset(name)
        assert sosmc.design(shape=name) == sosmc.preset(name)


def test_speed_and_shape_of_the_presets_and_of_a_retimed_one():
    ref = sosmc.speed_and_shape("reference")
    assert ref["omega0"] == pytest.approx(2.0, rel=1e-15)
    assert (ref["a2"], ref["a1"]) == pytest.approx((3.0, 3.0), rel=1e-12)
    assert "binomial" in ref["names"] and "reference" in ref["names"]
    s33 = sosmc.speed_and_shape("s33")
    assert s33["omega0"] == pytest.approx(5 ** (1 / 3), rel=1e-12)
    assert s33["coefficients"] == {"p2": 5.0, "p1": 12.0, "p0": 5.0}
    fast = sosmc.speed_and_shape(sosmc.design(preset="s33", omega0=2))
    assert fast["omega0"] == pytest.approx(2.0, rel=1e-12)
    assert (fast["a2"], fast["a1"]) == pytest.approx((s33["a2"], s33["a1"]), rel=1e-12)
    assert "s33" in fast["names"]
    # The scenario's own {"shape", "omega0"} form reads the same.
    same = sosmc.speed_and_shape({"shape": "itae-opt", "omega0": 2})
    assert same == sosmc.speed_and_shape(sosmc.design(shape="itae-opt", omega0=2))


def test_the_shapes_are_the_prototypes_then_the_presets():
    names = list(sosmc.shapes())
    for n in ["binomial", "butterworth", "bessel", "itae", "itae-opt", "iae-opt", "itae-opt-ff"]:
        assert n in names
    assert names[-len(sosmc.presets()) :] == sosmc.presets()
    assert all(isinstance(v, str) and v for v in sosmc.shapes().values())


def test_a_designed_flight_is_the_clis_shape_and_omega0(cli):
    want = json.loads(run_cli(cli, "run", "--json", "--checksum", "--shape", "itae-opt", "--omega0", "2"))
    assert _fly(sosmc.design(shape="itae-opt", omega0=2)).checksum == want["checksum"]
    want = json.loads(run_cli(cli, "run", "--json", "--checksum", "--preset", "s33", "--omega0", "2"))
    r = _fly(sosmc.design(preset="s33", omega0=2))
    assert r.checksum == want["checksum"]
    assert r.metrics["rmse"] == want["metrics"]["rmse"]


def test_bad_speed_and_shape_input_is_refused_by_name():
    for bad in [0, -1.0, math.inf, math.nan]:
        with pytest.raises(ValueError, match="omega0"):
            sosmc.design(shape="itae", omega0=bad)
        with pytest.raises(ValueError, match="omega0"):
            sosmc.design(preset="s33", omega0=bad)
    with pytest.raises(ValueError, match="omega0"):
        sosmc.design(shape="itae")
    with pytest.raises(ValueError, match=r"shape: .*unknown shape `nope`.*itae-opt"):
        sosmc.design(shape="nope", omega0=2)
    with pytest.raises(ValueError, match="shape: .*not Hurwitz"):
        sosmc.design(shape={"a2": 0.5, "a1": 1.0}, omega0=2)
    with pytest.raises(ValueError, match="shape"):
        sosmc.design(shape={"a2": 2.0}, omega0=2)
    with pytest.raises(ValueError, match="preset: "):
        sosmc.design(preset="nope", omega0=2)
    with pytest.raises(ValueError, match="preset and shape"):
        sosmc.design(shape="itae", preset="s33", omega0=2)
    with pytest.raises(ValueError, match="shape"):
        sosmc.design()
    with pytest.raises(TypeError, match="omega0"):
        sosmc.design(shape="itae", omega0="2")
    with pytest.raises(ValueError, match="design: .*not Hurwitz"):
        sosmc.speed_and_shape({"coefficients": {"p2": 1.0, "p1": 0.5, "p0": 1.0}})
    with pytest.raises(ValueError, match="design"):
        sosmc.speed_and_shape("nope")
