"""What a run returns: its metrics (exactly the CLI's ``--json``, as Python objects), its time history as NumPy
arrays at full precision, its events; and tables (a sweep's) as dicts of arrays."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .errors import DorsalError

__all__ = ["Run", "Table"]


class Table(dict):
    """Columns by name, each a 1-D NumPy array (float64, or bool for true/false columns), in the CSV's order."""

    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame`` (needs pandas: ``pip install dorsal[pandas]``)."""
        import pandas as pd

        return pd.DataFrame({k: v for k, v in self.items()})

    @property
    def rows(self) -> int:
        """The number of rows."""
        return len(next(iter(self.values()))) if self else 0

    @staticmethod
    def concat(tables: Sequence["Table"]) -> "Table":
        """The rows of ``tables`` one after the other (the same columns)."""
        if not tables:
            return Table()
        return Table({k: np.concatenate([t[k] for t in tables]) for k in tables[0]})


class Run:
    """One maneuver's result.

    - ``metrics``: a dict with exactly the keys and values of the CLI's ``--json``;
    - ``t``: the output times (s), a float64 array;
    - ``table``: the time history, a :class:`Table` keyed by the CSV's column names (``x_m``, ``heading_deg``, …;
      ``docs/maneuvers.md``) at full precision (the CSV rounds them); an absent setpoint is NaN; computed when
      first asked for;
    - ``events``: the program steps that fired, a list of ``(time_s, label)``;
    - ``ended_by``: ``duration``, ``stop``, ``broached``, ``seabed`` or ``last_waypoint``;
    - ``runs``: every run behind the metrics (a pull-out's turn to port, a spiral's branches), each a ``Run``.

    A run saves its CSV and recording as the CLI writes them (from the run kept, not simulated again). It pickles
    its data (metrics, events, table), not the simulation: a run unpickled cannot save.
    """

    def __init__(self, metrics: Dict[str, Any], handle: Any, outcome: Any):
        self._handle = handle
        self._outcome = outcome
        self._table: Optional[Table] = None
        self.metrics: Dict[str, Any] = metrics
        self.label: str = handle.label
        self.events: List[Tuple[float, str]] = list(handle.events)
        self.ended_by: str = handle.ended_by
        self.end_time_s: float = handle.end_time_s
        self.runs: List[Run] = [self]

    @classmethod
    def _of(cls, outcome: Any) -> "Run":
        """The primary run of an outcome (the extension's) with every run of it beside it."""
        metrics = outcome.metrics()
        all_runs = [cls(metrics, h, outcome) for h in outcome.runs()]
        all_runs[0].runs = all_runs
        return all_runs[0]

    @property
    def table(self) -> Table:
        """The time history (computed from the run the first time it is asked for)."""
        if self._table is None:
            self._table = Table(self._handle.table())
        return self._table

    def __getstate__(self) -> Dict[str, Any]:
        # The data travel, not the engine's run: the table is computed before pickling.
        state = dict(self.__dict__)
        state["_table"] = self.table
        state["_handle"] = None
        state["_outcome"] = None
        return state

    @property
    def t(self) -> np.ndarray:
        """The output times (s)."""
        return self.table["time_s"]

    def to_pandas(self) -> Any:
        """The time history as a ``pandas.DataFrame``."""
        return self.table.to_pandas()

    def _kept(self, what: str) -> Any:
        if self._handle is None:
            raise DorsalError(f"{what}: an unpickled run keeps its data, not its simulation; save before pickling")
        return self._handle

    def save_csv(self, path: "os.PathLike[str] | str") -> None:
        """Writes this run's time history as the CLI's ``--csv PATH`` does (atomically, the same bytes)."""
        self._kept("save_csv").save_csv(os.fspath(path))

    def save_rrd(self, path: "os.PathLike[str] | str") -> None:
        """Writes the rerun recording of the maneuver's runs as the CLI's ``--rrd PATH`` writes it."""
        self._kept("save_rrd")
        self._outcome.save_rrd(os.fspath(path))

    def save_mcap(self, path: "os.PathLike[str] | str") -> None:
        """Writes the MCAP log (ROS 2 messages: pose, tf, twist, wrenches, controls, path, events, the hull) of the
        maneuver's runs as the CLI's ``--mcap PATH`` writes it (``docs/mcap.md``)."""
        self._kept("save_mcap")
        self._outcome.save_mcap(os.fspath(path))

    def __repr__(self) -> str:
        return f"<dorsal.Run {self.label!r}: {len(self.t)} samples to {self.end_time_s:.2f} s, ended by {self.ended_by}>"
