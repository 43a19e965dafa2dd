"""A sweep sharded over a Dask cluster returns the in-process sweep's table."""

from __future__ import annotations

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

import dorsal  # noqa: E402
import dorsal.dask  # noqa: E402


def test_a_10000_point_sweep_on_a_local_cluster_equals_the_in_process_one():
    axes = dict(rudder="1:25:1", dorsal_x="-0.3:0.35:0.05", dorsal_angle="-20:20:1.4", duration=10, sample_rate=1)
    points = dorsal.sweep_points(**axes)
    assert len(points) == 25 * 14 * 29 == 10150
    local = dorsal.sweep(**axes)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = dorsal.dask.sweep(client, **axes)
    assert list(remote) == list(local) and remote.rows == local.rows == 10150
    for name in local:
        np.testing.assert_array_equal(remote[name], local[name], err_msg=name)


def test_shards_cover_the_points_in_order():
    points = dorsal.sweep_points(rudder=[5, 10, 15], dorsal_x=[0.0, 0.1, 0.2])
    parts = dorsal.dask.shards(points, 4)
    assert [p.index for part in parts for p in part] == list(range(9))
    assert [len(p) for p in parts] == [3, 2, 2, 2]
