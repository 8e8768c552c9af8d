"""Studies flown by a Python law (``controller=`` of batch, montecarlo, sweep)."""

from __future__ import annotations

import pytest

import sosmc


def short(duration: float = 2.0) -> dict:
    sc = sosmc.paper()
    sc["duration"] = duration
    return sc


class Counting:
    """The paper's own law as a Python object, counting its resets."""

    def __init__(self, sc: dict) -> None:
        self.law = sosmc.Law(sc)
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1
        self.law.reset()

    def update(self, t, state, reference):
        return self.law.update(t, state, reference)


def test_a_batch_flown_by_a_python_law_has_each_runs_own_metrics():
    base = short()
    heavy = short()
    heavy["plant"]["m"] = base["plant"]["m"] * 1.2
    law = Counting(base)
    st = sosmc.batch({"nominal": base, "heavy": heavy}, controller=law)
    assert law.resets == 2, "reset() starts each run"
    assert [r["group"] for r in st.rows] == ["nominal", "heavy"]
    for row, sc in zip(st.rows, (base, heavy)):
        alone = sosmc.run(sc, controller=Counting(base))
        assert row["status"] == "ok"
        for axis in ("x", "y", "z", "psi"):
            assert row["rmse." + axis] == alone.metrics["rmse"][axis]
    # The heavy plant flown by the nominal law tracks differently.
    assert st.rows[0]["rmse.z"] != st.rows[1]["rmse.z"]


def test_a_python_law_study_is_marked_and_never_merged_with_the_rust_laws():
    kw = dict(runs=2, spread=10, seed=3, scenario=short(1.0))
    rust = sosmc.montecarlo(**kw, shard=(1, 2))
    py = sosmc.montecarlo(**kw, shard=(2, 2), controller=Counting(short(1.0)))
    assert py.header["fingerprint"].startswith(rust.header["fingerprint"] + "+python:")
    assert py.header["fingerprint"].endswith("Counting")
    with pytest.raises(ValueError):
        sosmc._sosmc.merge([rust.part, py.part])
    both = sosmc.montecarlo(**kw, controller=Counting(short(1.0)))
    half = sosmc.montecarlo(**kw, shard=(1, 2), controller=Counting(short(1.0)))
    assert sosmc._sosmc.merge([half.part, py.part]) == both.part


def test_an_unstable_design_flown_by_a_python_law_is_not_unstable():
    sc = short(1.0)
    bad = short(1.0)
    bad["controller"]["placement"]["x_theta"] = {"real_and_pair": {"real": 3.0, "re": -2.0, "im": 2.0}}
    own = sosmc.batch([bad])
    assert own.rows[0]["status"] == "unstable"
    st = sosmc.batch([bad], controller=Counting(sc))
    assert st.rows[0]["status"] == "ok"


def test_a_python_law_that_raises_stops_the_study():
    class Boom:
        calls = 0

        def update(self, t, x, r):
            Boom.calls += 1
            if Boom.calls == 1500:
                raise RuntimeError("law broke")
            return (5.0, 0.0, 0.0, 0.0)

    with pytest.raises(RuntimeError, match="law broke"):
        sosmc.batch([short(1.0), short(1.0)], controller=Boom())
    assert Boom.calls == 1500, "nothing is flown after the law raised"
    with pytest.raises(TypeError, match="no method update"):
        sosmc.batch([short(1.0)], controller=object())
