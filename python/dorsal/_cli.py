"""The command line in process: keyword arguments turned into dorsal's flags (``dorsal_x`` is ``--dorsal-x``), run
by the extension with the GIL released, and the CLI's messages turned back into the keywords' names."""

from __future__ import annotations

import json
import math
import numbers
import os
import re
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Dict, Iterator, List, Optional, Sequence

from . import _dorsal
from ._dorsal import DorsalError

__all__ = ["DorsalError", "Inline", "call", "call_json", "flag_args", "keyword_message", "number"]


def number(name: str, value: Any) -> str:
    """A number as the CLI reads it: ints as they are, floats by their shortest round-trip form."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise DorsalError(f"{name}: expected a number, got {type(value).__name__} {value!r}")
    if isinstance(value, numbers.Integral):
        return str(int(value))
    v = float(value)
    if not math.isfinite(v):
        raise DorsalError(f"{name} {v}: not a finite number")
    return repr(v)


def _value(name: str, value: Any) -> str:
    """A flag's value: a number, a string as given, a list or tuple as a comma list (a sweep's axis)."""
    if isinstance(value, str):
        return value
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, (list, tuple)) or type(value).__name__ == "ndarray":
        items = list(value)
        if not items:
            raise DorsalError(f"{name}: an empty list")
        return ",".join(number(name, v) for v in items)
    return number(name, value)


def flag_args(kwargs: Dict[str, Any]) -> List[str]:
    """The flags of keyword arguments: ``True`` gives the bare flag, ``False`` and ``None`` give nothing."""
    argv: List[str] = []
    for name, value in kwargs.items():
        if value is None or value is False:
            continue
        flag = "--" + name.replace("_", "-")
        if value is True:
            argv.append(flag)
        else:
            argv += [flag, _value(name, value)]
    return argv


_FLAG = re.compile(r"(?<![\w-])--([a-z][a-z0-9]*(?:-[a-z0-9]+)*)")


def keyword_message(message: str, renames: Optional[Dict[str, str]] = None) -> str:
    """The CLI's message with each ``--flag`` named by its Python keyword (``--dorsal-x`` is ``dorsal_x``), and
    ``renames`` (temporary file paths, say) replaced."""
    for old, new in (renames or {}).items():
        message = message.replace(old, new)
    message = message.replace("unexpected argument", "unexpected keyword argument")
    return _FLAG.sub(lambda m: m.group(1).replace("-", "_"), message)


class Inline:
    """A file argument given by its text (a vehicle with overrides, a maneuver given as TOML or a dict): written
    to a temporary file for each invocation, named ``name`` in messages."""

    def __init__(self, text: str, name: str) -> None:
        self.text = text
        self.name = name

    def __repr__(self) -> str:
        return f"<{self.name}>"


def call(argv: Sequence[Any]) -> Dict[str, Any]:
    """Runs the command line ``argv`` (without the program name; :class:`Inline` items become temporary files):
    ``stdout`` and ``runs`` (see the extension's ``invoke``); a ``DorsalError`` names the keyword."""
    with _materialized(list(argv)) as (args, renames):
        try:
            return _dorsal.invoke(args)
        except DorsalError as e:
            raise DorsalError(keyword_message(str(e), renames)) from None


def call_json(argv: Sequence[Any]) -> Any:
    """Runs ``argv`` with ``--json``: the JSON the CLI prints, and the runs."""
    out = call(list(argv) + ["--json"])
    return json.loads(out["stdout"]), out["runs"]


@contextmanager
def _materialized(argv: List[Any]) -> Iterator[Any]:
    """``argv`` with each :class:`Inline` written to a temporary file (removed afterwards), and the renames
    that put the inline's name back in messages."""
    paths: List[str] = []
    renames: Dict[str, str] = {}
    args: List[str] = []
    try:
        for a in argv:
            if isinstance(a, Inline):
                fd, path = tempfile.mkstemp(prefix="dorsal-", suffix=".toml")
                paths.append(path)
                with os.fdopen(fd, "w", encoding="utf-8") as f:
                    f.write(a.text)
                renames[path] = a.name
                args.append(path)
            else:
                args.append(str(a))
        yield args, renames
    finally:
        for path in paths:
            try:
                os.unlink(path)
            except OSError:
                pass
