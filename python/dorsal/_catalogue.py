"""The maneuver functions, built from the library's catalogue: each maneuver's keywords, their kinds, defaults and
meanings are the library's (``_dorsal.maneuvers()``), so that a maneuver added there is a function here, with its
signature and its docstring, and nothing is written twice."""

from __future__ import annotations

import inspect
import re
from typing import Any, Callable, Dict, List

from . import _dorsal
from .run import Run

#: The catalogue's maneuvers, in order: ``key``, ``description``, ``parameters`` (each ``keyword``, ``field``,
#: ``kind``, ``value_name``, ``help``, ``presence``, ``positional``, and ``choices`` or ``default`` by kind) and
#: ``defaults`` (the default parameters, by field).
CATALOGUE: List[Dict[str, Any]] = _dorsal.maneuvers()

#: The type of each kind of keyword.
_TYPES = {"number": "float", "positive": "float", "count": "int", "choice": "str", "switch": "bool", "angles": "Range"}


def function_name(key: str) -> str:
    """The Python name of maneuver ``key`` (``depth-change`` is ``depth_change``)."""
    return key.replace("-", "_")


def _default(parameter: Dict[str, Any], defaults: Dict[str, Any]) -> Any:
    """The default a reader is told: the spec's (``None`` for a required or optional parameter)."""
    if parameter["presence"] != "defaulted":
        return None
    if parameter["kind"] == "angles":
        return parameter["default"]
    return defaults.get(parameter["field"])


def _python_text(text: str) -> str:
    """A help text with its keywords in backquotes written as Python keywords (``no_dorsal``)."""
    return re.sub(r"`([a-z_]+)`", r"``\1``", text)


def _docstring(entry: Dict[str, Any], shared: str) -> str:
    """The function's docstring: the description, each keyword with its meaning, kind and default."""
    lines = [f"{entry['description']} (``dorsal {entry['key']}``).", ""]
    for p in entry["parameters"]:
        default = _default(p, entry["defaults"])
        kind = p["kind"]
        if kind == "choice":
            meaning = "; ".join(f"``{c['name']!r}``: {_python_text(c['help'])}" for c in p["choices"])
            extra = f" One of: {meaning}."
        else:
            extra = ""
        said = {"required": "required", "optional": "optional"}.get(p["presence"], f"default {default!r}")
        if kind == "switch":
            said = "default False"
        lines.append(f"- ``{p['keyword']}``: {_python_text(p['help'])} ({said}).{extra}")
    lines += ["", shared]
    return "\n".join(lines)


def signature(entry: Dict[str, Any], *, method: bool, options: str) -> inspect.Signature:
    """The signature of maneuver ``entry``'s function (``method``: with ``self`` first): its positional keywords,
    then the others keyword-only, then ``**options`` annotated ``options`` (the shared keywords)."""
    parameters = []
    if method:
        parameters.append(inspect.Parameter("self", inspect.Parameter.POSITIONAL_OR_KEYWORD))
    for p in entry["parameters"]:
        kind = inspect.Parameter.POSITIONAL_OR_KEYWORD if p["positional"] else inspect.Parameter.KEYWORD_ONLY
        annotation = _TYPES[p["kind"]]
        if p["presence"] == "required":
            parameters.append(inspect.Parameter(p["keyword"], kind, annotation=annotation))
        elif p["kind"] == "switch":
            parameters.append(inspect.Parameter(p["keyword"], kind, default=False, annotation=annotation))
        else:
            parameters.append(inspect.Parameter(p["keyword"], kind, default=None, annotation=f"Optional[{annotation}]"))
    parameters.append(inspect.Parameter("options", inspect.Parameter.VAR_KEYWORD, annotation=options))
    return inspect.Signature(parameters, return_annotation="Run")


def maneuver_function(
    entry: Dict[str, Any], call: Callable[..., Run], *, method: bool, options: str, shared: str
) -> Callable[..., Run]:
    """The function of maneuver ``entry``: its arguments bound by its :func:`signature`, then
    ``call([self,] key, own, options)`` with its own keywords (``None``: not given) and the shared ones."""
    sig = signature(entry, method=method, options=options)
    own_names = [p["keyword"] for p in entry["parameters"]]
    key = entry["key"]

    def maneuver(*args: Any, **kwargs: Any) -> Run:
        bound = sig.bind(*args, **kwargs)
        given = bound.arguments
        own = {name: given.get(name) for name in own_names}
        head = (given["self"],) if method else ()
        return call(*head, key, own, dict(given.get("options", {})))

    maneuver.__name__ = function_name(key)
    maneuver.__qualname__ = f"Simulator.{maneuver.__name__}" if method else maneuver.__name__
    maneuver.__doc__ = _docstring(entry, shared)
    maneuver.__signature__ = sig  # type: ignore[attr-defined]
    return maneuver
