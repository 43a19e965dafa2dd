"""What a run returns: its metrics (the CLI's ``--json``), its time history as NumPy arrays, its events; and
tables (a sweep's) as dicts of arrays."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from ._cli import call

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
      ``docs/maneuvers.md``); an empty setpoint is NaN; computed when first asked for;
    - ``events``: the program steps that fired, a list of ``(time_s, label)``;
    - ``ended_by``: ``duration``, ``stop``, ``broached``, ``seabed`` or ``last_waypoint``;
    - ``runs``: every run behind the metrics (a pull-out's turn to port, a spiral's branches), each a ``Run``.

    A run pickles (its data, not the simulation) and saves its CSV and recording as the CLI writes them.
    """

    def __init__(self, argv: Sequence[Any], metrics: Dict[str, Any], handle: Any, runs: List["Run"]):
        self._argv = list(argv)
        self._handle = handle
        self._table: Optional[Table] = None
        self.metrics: Dict[str, Any] = metrics
        self.label: str = handle.label
        self.events: List[Tuple[float, str]] = [(float(t), str(label)) for t, label in handle.events]
        self.ended_by: str = handle.ended_by
        self.end_time_s: float = float(handle.end_time_s)
        self.runs: List[Run] = runs

    @classmethod
    def _of(cls, argv: Sequence[Any], metrics: Dict[str, Any], handles: List[Any]) -> "Run":
        """The primary run (the first) with every run of the invocation beside it."""
        all_runs = [cls(argv, metrics, h, []) for h in handles]
        primary = all_runs[0]
        primary.runs = all_runs
        for r in all_runs[1:]:
            r.runs = [r]
        return primary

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
        return state

    @property
    def t(self) -> np.ndarray:
        """The output times (s)."""
        return self.table["time_s"]

    def to_pandas(self) -> Any:
        """The time history as a ``pandas.DataFrame``."""
        return self.table.to_pandas()

    def _save(self, flag: str, path: "os.PathLike[str] | str") -> None:
        # The same invocation again, writing the file as the CLI writes it (atomically; the same numbers: the
        # engine is deterministic).
        call(self._argv + [flag, os.fspath(path)])

    def save_csv(self, path: "os.PathLike[str] | str") -> None:
        """Writes the time history as the CLI's ``--csv PATH`` does."""
        self._save("--csv", path)

    def save_rrd(self, path: "os.PathLike[str] | str") -> None:
        """Writes the rerun recording the CLI's ``--rrd PATH`` writes."""
        self._save("--rrd", path)

    def __repr__(self) -> str:
        return f"<dorsal.Run {self.label!r}: {len(self.t)} samples to {self.end_time_s:.2f} s, ended by {self.ended_by}>"
