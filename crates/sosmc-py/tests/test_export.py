"""sosmc.export: the firmware's design, as `sosmc export` writes it."""

import json

import pytest

import sosmc

from conftest import run_cli


def test_export_json_equals_the_cli(cli):
    d = sosmc.export(format="json", source="the paper's scenario (the default)")
    assert d == json.loads(run_cli(cli, "export", "--format", "json"))
    assert d["scenario"] == "paper" and d["forced"] is False
    assert d["sosmc"]["x_theta"] == [6.0, 12.0, 8.0]


def test_export_c_names_the_scenario():
    sc = sosmc.paper()
    sc["name"] = "bench-a"
    sc["controller"]["placement"]["x_theta"] = sosmc.preset("s33")
    text = sosmc.export(sc, format="c")
    assert "scenario `bench-a`, design from Python" in text
    assert ".x_theta = { 5.0f, 12.0f, 5.0f }" in text


def test_an_unstable_design_is_refused_unless_forced():
    sc = sosmc.paper()
    sc["controller"]["placement"]["x_theta"] = {"real_poles": [-1.0, -2.0, 0.5]}
    with pytest.raises(ValueError, match="not Hurwitz"):
        sosmc.export(sc)
    d = sosmc.export(sc, force=True)
    assert d["forced"] is True and d["stable"] is False


def test_a_bad_format_is_named():
    with pytest.raises(ValueError, match="unknown format `fortran`"):
        sosmc.export(format="fortran")
