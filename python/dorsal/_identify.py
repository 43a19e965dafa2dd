"""Identification from a free-running trial (``dorsal identify``): Nomoto's first- or second-order model, or the
linear sway–yaw (heave–pitch) model, by equation error refined by output error, with bootstrap intervals
(``docs/identification.md``). The record is a :class:`Run` (a trial flown by :meth:`Simulator.trial`), a
:class:`Table` or dict of columns named as ``dorsal run --csv``'s (or mapped by ``columns``), or a CSV file's path.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional, Union

import numpy as np

from . import _dorsal
from .errors import ParameterError
from .run import Run
from .simulator import _complex_eigenvalues, _real, _text, _whole

__all__ = ["identify"]

Record = Union[Run, Mapping[str, Any], str, "os.PathLike[str]"]


def _source(name: str, record: Any) -> Any:
    """A record as the extension reads it: a path, or (names, values) of its columns."""
    if isinstance(record, (str, os.PathLike)):
        return os.fspath(record)
    if isinstance(record, Run):
        record = record.table
    if isinstance(record, Mapping):
        names = [str(k) for k in record]
        return names, [np.asarray(record[k], dtype=float).tolist() for k in record]
    raise ParameterError(f"{name}: expected a Run, a dict of columns or a CSV file's path, got {type(record).__name__}", name)


def _arrays(value: Any) -> Any:
    """The result with its matrices (``A``, ``B``, ``correlation``, their intervals) as ndarrays and its eigenvalues
    complex."""
    value = _complex_eigenvalues(value)
    if isinstance(value, dict):
        return {
            k: np.asarray(v, dtype=float)
            if (k in ("A", "B", "correlation", "value", "std_error", "interval", "parameters") or k.endswith("_interval"))
            and isinstance(v, list)
            else _arrays(v)
            for k, v in value.items()
        }
    return value


def identify(
    record: Record,
    model: str,
    *,
    plane: str = "horizontal",
    columns: Optional[Mapping[str, str]] = None,
    bootstrap: int = 200,
    seed: int = 1,
    confidence: float = 0.95,
    smoothing: float = 0.5,
    noise: Optional[float] = None,
    noise_seed: int = 1,
    validate: Optional[Record] = None,
) -> Dict[str, Any]:
    """Identifies ``model`` (``"nomoto1"``, ``"nomoto2"``, ``"linear"``) in ``plane`` (``"horizontal"``;
    ``"vertical"`` for the linear heave–pitch model) from ``record``: ``dorsal identify FILE --model MODEL --json``.

    ``columns`` maps a channel (``time``, ``u``, ``v``, ``r``, ``heading``, ``rudder``, ``w``, ``q``, ``pitch``,
    ``depth``, ``stern_plane``) to a column, ``"NAME"`` or ``"NAME:deg"``; ``bootstrap`` replicates (0: no
    intervals) seeded ``seed`` at ``confidence``; ``smoothing`` the derivatives' half-window (s); ``noise`` adds
    Gaussian noise of that fraction of each channel's standard deviation (seeded ``noise_seed``); ``validate``
    scores the model on a second record. The eigenvalues are complex arrays; ``A``, ``B``, ``correlation`` and
    the ``*_interval`` values are arrays.
    """
    mappings = []
    for key, column in (columns or {}).items():
        if not isinstance(column, str):
            raise ParameterError(f"columns: {key}: expected a column's name, got {type(column).__name__}", "columns")
        mappings.append(f"{key}={column}")
    result = _dorsal.identify(
        _source("record", record),
        _text("model", model),
        plane=_text("plane", plane),
        columns=mappings,
        bootstrap=_whole("bootstrap", bootstrap, -(2**63), 2**63 - 1),
        seed=_whole("seed", seed, 0, 2**64 - 1),
        confidence=_real("confidence", confidence),
        smoothing=_real("smoothing", smoothing),
        noise=_real("noise", noise),
        noise_seed=_whole("noise_seed", noise_seed, 0, 2**64 - 1),
        validate=None if validate is None else _source("validate", validate),
    )
    return _arrays(result)
