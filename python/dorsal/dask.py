"""Sweeps that outgrow one machine: a sweep's points split into shards and run on a Dask cluster, returning the
same table as the in-process :func:`dorsal.sweep` (``pip install dorsal[dask]``)::

    from distributed import Client
    import dorsal.dask
    client = Client("tcp://scheduler:8786")        # a real cluster: its scheduler's address
    table = dorsal.dask.sweep(client, rudder="1:30:1", dorsal_x="-0.4:0.4:0.01")
"""

from __future__ import annotations

from typing import Any, List, Optional

from . import SweepPoint, Table, run_points, sweep_points

__all__ = ["sweep"]


def shards(points: List[SweepPoint], count: int) -> List[List[SweepPoint]]:
    """``points`` in ``count`` contiguous shards of near-equal size (fewer when there are fewer points)."""
    count = max(1, min(count, len(points)))
    size, extra = divmod(len(points), count)
    out, start = [], 0
    for k in range(count):
        end = start + size + (1 if k < extra else 0)
        out.append(points[start:end])
        start = end
    return out


def sweep(client: Any, rudder: Any, *, shard_count: Optional[int] = None, **axes: Any) -> Table:
    """``dorsal.sweep(rudder, **axes)`` on the cluster of ``client`` (a ``distributed.Client``): the points in
    ``shard_count`` shards (default four per worker), each run by :func:`dorsal.run_points` on a worker (on all of
    its cores), the rows gathered in the sweep's order."""
    points = sweep_points(rudder, **axes)
    if not points:
        return Table()
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    parts = shards(points, shard_count or 4 * workers)
    futures = client.map(run_points, parts, pure=False)
    return Table.concat(client.gather(futures))
