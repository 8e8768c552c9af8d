"""sosmc.dask on a LocalCluster of 2 worker processes: equal to the local call."""

from __future__ import annotations

import pytest

import sosmc

distributed = pytest.importorskip("dask.distributed")
import sosmc.dask  # noqa: E402


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as c:
        yield c


def test_montecarlo_on_dask_equals_the_local_call(client):
    kw = dict(runs=5, spread=15, seed=3, presets=["reference", "s33"], controllers=["pid"])
    local = sosmc.montecarlo(**kw)
    remote = sosmc.dask.montecarlo(client, **kw)
    assert remote == local
    assert remote.to_csv() == local.to_csv()
    assert remote.rows == local.rows and remote.summary == local.summary
    assert sosmc.dask.montecarlo(client, shards=7, **kw) == local


def test_sweep_and_batch_on_dask_equal_the_local_calls(client):
    kw = dict(x="real=-0.5:-2:3", y="re=-2.2:-3:2", hold={"im": 2.2})
    assert sosmc.dask.sweep(client, **kw) == sosmc.sweep(**kw)
    patches = [{"preset": p} for p in sosmc.presets()] + [{"plant": {"m": -1}}]
    assert sosmc.dask.batch(client, patches=patches, shards=3) == sosmc.batch(patches=patches)


def test_dask_refuses_a_shard_and_bad_arguments_before_sending(client):
    with pytest.raises(TypeError, match="shards"):
        sosmc.dask.montecarlo(client, runs=2, shard=(1, 2))
    with pytest.raises(ValueError, match="spread"):
        sosmc.dask.montecarlo(client, runs=2, spread=-1)
