#!/usr/bin/env python3
"""Mutation campaign against the release (or given) dorsal binary: mutated vehicle, maneuver and scenario files,
extreme flags, outputs aimed at inputs, a full standard output and work that is large in time. Every run must end
with exit 0 or 2, never panic or hang, print no NaN or inf, and an exit 0 must report a physically sane result; an
exit 2 must say one `error:` line; no run may change a file it was given or leave a file behind. The classes:

* vehicle files (`dorsal coeffs`, `dorsal turn`): every numeric field of a preset vehicle file set to 0, negative,
  NaN, inf, 1e300, 1e-300, a wrong type, deleted or duplicated; truncations and byte flips of the file;
* flags: extreme or malformed flag values;
* maneuver and scenario files (`dorsal run FILE --json`), from the shipped assets/maneuvers/*.toml and
  assets/scenarios/*.toml and what `dorsal zigzag --print-maneuver` and `dorsal depth-change --to 20
  --print-maneuver` print: every number (inline tables' too) set to 0, negative, ±NaN, ±inf, ±1e300, 1e-300, a
  string, a boolean, an array or a table; every line deleted or duplicated; every string and boolean of a wrong
  type; every table and array of tables a scalar. Required beyond exit 0 or 2:
  - every table written as an array (its values, `[]`, `[1.0]`; and the shapes `initial = [0.3, 50.0, 45.0]`,
    `autopilot = [true, true]`, `vehicle = ["remus100-trakht2019"]`, `[autopilot] gains = [1.0]`,
    `when = { yaw_rate_steady = [0.01, 5.0] }`, `step = [[...]]`), in the vehicle file too (`dorsal coeffs`):
    exit 2, "takes a table" and the field's name in the message;
  - an unknown key in every table (`[step.when]`, `[initial]`, `[autopilot.gains]`, `[vehicle]`, `[maneuver]`,
    the top; added where the file has none) and a second condition in every `when`: exit 2 naming the key;
  - huge files (10,001 steps; 5 MB of comment, of one label, of steps, of caption; a 5 MB vehicle file named by a
    maneuver or given as --vehicle or --uncertainty): exit 2 within 2 s; 10,000 steps (the limit, slow) and a
    4 MB file need only exit 0 or 2;
  - each file written back with every table inline: exit 0 (the control of the writer);
* outputs aimed at inputs: `--csv`, `--rrd` or `--mcap` of turn, zigzag, sweep (and `fmu --out`), stability, sensitivity, uncertainty and run
  naming the `--vehicle` file (the same path, `./`, absolute, `sub/../`, a hard link, or the vehicle given through
  a symbolic link), the `--uncertainty` file, the maneuver or scenario file (also through `./` and a hard link),
  the vehicle file a maneuver or scenario names (a scenario's ghost's too): exit 2, "the same file" in the
  message, and every input's bytes unchanged; a copy of the vehicle file is not the same file: exit 0;
* standard output on /dev/full (where there is one) for every subcommand, text and JSON, `--help`, `--version`,
  `--print-maneuver`, `sweep --csv -`, `--csv -`: exit 2 and "standard output" in the message;
* work large in time rather than in samples (`sweep --rudder 1:30:0.001 --duration 3600 --sample-rate 0.01`,
  `sweep --maneuver zigzag --switch 179 --switches 100 --sample-rate 1000`, `sweep --duration 7200`, pull-out
  and 6-DOF sweeps, `uncertainty --samples 100000`, large stability grids; marked slow): refused with exit 2
  within 5 s by a message that gives the projected work (a number), announced with its projected time (a long
  run within the bounds, stopped at 30 s), or finished within 30 s.

    python3 .ci/mutation-campaign.py [--dorsal target/release/dorsal] [--short N] [--seed S] [--keep DIR]

`--short N` runs a seeded random sample of N cases (CI), at most one in 100 of them slow (a slow case may take up
to 30 s); without it, every case (about 4,700). `--keep DIR` copies the files of each failing case to DIR.
"""

import argparse
import copy
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PRESET = os.path.join(ROOT, "assets", "vehicles", "remus100-trakht2019.toml")
MANEUVERS = os.path.join(ROOT, "assets", "maneuvers")
SCENARIOS = os.path.join(ROOT, "assets", "scenarios")
NUMBER_LINE = re.compile(r"^(\s*[A-Za-z_][A-Za-z0-9_]*\s*=\s*)(-?[0-9][0-9.eE+-]*)(.*)$")
TIMEOUT_S = 60
WORK_TIMEOUT_S = 30  # a work case still running then has run long, unannounced
WORK_REFUSE_S = 5  # a work case refused must be refused this fast
HUGE_S = 2  # a huge file must be refused this fast
SLOW_PER = 100  # --short: at most one slow case per this many
BIG = 5 * 1024 * 1024  # the huge files' size (dorsal reads at most 4 MiB)
BOGUS = "bogus_key"  # the unknown key added to tables
TAKES_A_TABLE = "takes a table"


def vehicle_cases(text, rng):
    """(label, file text) pairs."""
    lines = text.split("\n")
    numeric = [i for i, line in enumerate(lines) if NUMBER_LINE.match(line)]
    for i in numeric:
        prefix, value, rest = NUMBER_LINE.match(lines[i]).groups()
        key = prefix.strip().rstrip("=").strip()
        for label, new in [
            ("zero", "0.0"),
            ("negative", "-" + value if not value.startswith("-") else value[1:]),
            ("nan", "nan"),
            ("inf", "inf"),
            ("huge", "1e300"),
            ("tiny", "1e-300"),
            ("string", '"x"'),
        ]:
            mutated = list(lines)
            mutated[i] = prefix + new + rest
            yield f"{key}={label}", "\n".join(mutated)
        deleted = list(lines)
        del deleted[i]
        yield f"{key}=deleted", "\n".join(deleted)
        duplicated = list(lines)
        duplicated.insert(i, lines[i])
        yield f"{key}=duplicated", "\n".join(duplicated)
    for k in range(40):
        cut = rng.randrange(len(text))
        yield f"truncated@{cut}", text[:cut]
    raw = text.encode()
    for k in range(60):
        flipped = bytearray(raw)
        at = rng.randrange(len(flipped))
        flipped[at] ^= 1 << rng.randrange(8)
        yield f"byteflip@{at}", flipped.decode("utf-8", errors="replace")


FLAG_VALUES = ["0", "-1", "nan", "inf", "-inf", "1e300", "1e-300", "x", "", "1e-320"]


def flag_cases():
    """(label, argv) pairs of extreme flag values."""
    for flag in ["--rudder", "--dorsal-x", "--dorsal-area", "--dorsal-angle", "--duration", "--sample-rate", "--depth"]:
        for value in FLAG_VALUES:
            yield f"turn {flag}={value}", ["turn", "--rudder", "10", flag, value, "--json"]
    for flag in ["--speed", "--dorsal-x", "--dorsal-area", "--dorsal-angle"]:
        for value in FLAG_VALUES + ["0:1:1e-9", "1:0:0.1"]:
            yield f"stability {flag}={value}", ["stability", flag, value, "--json"]
    for flag in ["--switch", "--rudder"]:
        for value in FLAG_VALUES:
            yield f"zigzag {flag}={value}", ["zigzag", flag, value, "--json"]
    for sub, flag in [("pullout", "--rudder"), ("pullout", "--after"), ("pullout", "--turn-duration"),
                      ("spiral", "--step"), ("spiral", "--hold"), ("depth-change", "--to"),
                      ("depth-change", "--depth"), ("turn", "--rudder-area-ratio")]:
        for value in FLAG_VALUES:
            yield f"{sub} {flag}={value}", [sub, flag, value, "--json"]
    for flag in ["--dorsal-angle", "--dorsal-x", "--dorsal-area", "--dorsal-area-ratio", "--switch", "--duration"]:
        for value in FLAG_VALUES + ["0:1:1e-300", "1:0:0.1", "1,2,x", "nan:1:0.1"]:
            yield f"sweep {flag}={value}", ["sweep", "--rudder", "5", flag, value, "--duration", "5",
                                            "--sample-rate", "1"]
    # The sea (`--waves KEY=VALUE,…`): each key given each extreme value, on a 6-DOF turn and a sweep.
    for key in ["height", "period", "direction", "hs", "tp", "gamma", "spreading", "seed", "components"]:
        regular = key in ("height", "period", "direction")
        for value in FLAG_VALUES:
            if regular:
                sea = ",".join(f"{k}={value if k == key else v}" for k, v in [("height", "0.5"), ("period", "6")])
                sea += f",direction={value}" if key == "direction" else ""
            else:
                sea = f"spectrum=jonswap,hs=0.5,tp=7,{key}={value}" if key not in ("hs", "tp") else \
                    ",".join(["spectrum=pm"] + [f"{k}={value if k == key else v}" for k, v in [("hs", "0.5"), ("tp", "7")]])
            yield f"turn --waves {sea}", ["turn", "--rudder", "10", "--dof", "6", "--duration", "10", "--waves", sea,
                                          "--json"]
            yield f"sweep --waves {sea}", ["sweep", "--rudder", "5", "--duration", "5", "--sample-rate", "1",
                                           "--waves", sea]
    # The FMU's export: its fin flags and --dof given extreme values (the instance's own refusals: .ci/check-fmu.py).
    for flag in ["--dof", "--dorsal-x", "--dorsal-area", "--dorsal-angle"]:
        for value in FLAG_VALUES:
            yield f"fmu {flag}={value}", ["fmu", "--out", "o.fmu", flag, value]
    for value in FLAG_VALUES:
        yield f"sweep --rudder={value}", ["sweep", "--rudder", value, "--duration", "5", "--sample-rate", "1"]
        yield f"uncertainty --samples={value}", ["uncertainty", "--samples", value, "--json"]
        yield f"sensitivity --step={value}", ["sensitivity", "--step", value, "--maneuver", "stability", "--json"]


def tank_and_trial_cases():
    """(label, argv) pairs of extreme `dorsal tank` and `dorsal trial` flag values."""
    for test in ["static-drift", "rotating-arm", "static-pitch", "pure-sway", "pure-yaw", "pure-pitch"]:
        for flag in ["--speed", "--range", "--points", "--amplitude", "--frequency", "--cycles", "--drift"]:
            for value in FLAG_VALUES:
                yield f"tank {test} {flag}={value}", ["tank", test, flag, value, "--json"]
    for flag in ["--amplitude", "--step", "--start", "--duration", "--sample-rate", "--bits", "--switch", "--dof"]:
        for value in FLAG_VALUES:
            for input_ in ["3211", "prbs", "zigzag"]:
                yield f"trial {input_} {flag}={value}", ["trial", "--input", input_, "--amplitude", "1", flag, value]


def trial_csv(rows=400):
    """A synthetic trial's record in `dorsal run --csv`'s columns: a 3-2-1-1 rudder and a first-order yaw response."""
    lines = ["time_s,u_m_s,v_m_s,r_deg_s,heading_deg,rudder_deg"]
    r = psi = 0.0
    for k in range(rows):
        t = 0.05 * k
        step = t - 5.0
        rudder = 0.0
        for start, end, sign in [(0, 3, 1), (3, 5, -1), (5, 6, 1), (6, 7, -1)]:
            if start <= step < end:
                rudder = 0.5 * sign
        r += 0.05 * (2.0 * rudder - r) / 2.0
        psi += 0.05 * r
        lines.append(f"{t:.4f},1.4,{-0.02 * r:.6f},{r:.6f},{psi:.6f},{rudder}")
    return "\n".join(lines) + "\n"


def identify_cases(rng):
    """Cases of `dorsal identify` on a synthetic record: extreme flag values, mis-mapped columns, and the record's
    bytes flipped, cells emptied or made non-finite, rows dropped or reordered."""
    body = trial_csv()
    base = ["identify", "t.csv", "--bootstrap", "3"]
    for model in ["nomoto1", "nomoto2", "linear"]:
        yield Case(f"identify {model}", base + ["--model", model, "--json"], files={"t.csv": body})
    for flag in ["--bootstrap", "--seed", "--confidence", "--smoothing", "--noise", "--noise-seed"]:
        for value in FLAG_VALUES:
            yield Case(f"identify {flag}={value}", ["identify", "t.csv", "--model", "nomoto1", "--bootstrap", "2",
                                                    flag, value, "--json"], files={"t.csv": body})
    for mapping in ["r=heading_deg", "r=nothing", "r=r_deg_s:grad", "x=r_deg_s", "r=", "=r_deg_s", "time=u_m_s",
                    "rudder=v_m_s:rad", "heading=r_deg_s"]:
        yield Case(f"identify --column {mapping}", base + ["--model", "linear", "--column", mapping, "--json"],
                   files={"t.csv": body})
    yield Case("identify --validate itself", base + ["--model", "linear", "--validate", "t.csv", "--json"],
               files={"t.csv": body})
    yield Case("identify --plane vertical", base + ["--model", "linear", "--plane", "vertical"], files={"t.csv": body})
    lines = body.split("\n")
    mutated = []
    for i in range(40):
        data = bytearray(body.encode())
        at = rng.randrange(len(data))
        data[at] ^= 1 << rng.randrange(8)
        mutated.append((f"byteflip@{at}", bytes(data)))
    for row in [1, 57, 200, 399]:
        for cell in ["", "nan", "inf", "-1e309", "x", "1,2"]:
            edited = list(lines)
            cells = edited[row].split(",")
            cells[rng.randrange(len(cells))] = cell
            edited[row] = ",".join(cells)
            mutated.append((f"row {row} cell {cell!r}", "\n".join(edited)))
    mutated += [("header only", lines[0] + "\n"), ("empty", ""), ("reversed rows", "\n".join([lines[0]] + lines[1:][::-1])),
                ("duplicated row", "\n".join(lines[:100] + [lines[99]] + lines[100:])),
                ("30 rows", "\n".join(lines[:31])), ("constant rudder", body.replace(",0.5\n", ",0.0\n").replace(",-0.5\n", ",0.0\n"))]
    for label, data in mutated:
        yield Case(f"identify record {label}", base + ["--model", "linear", "--json"], files={"t.csv": data})


class Case:
    """One run of the binary, in the work directory: its arguments; the files it is given (written before it,
    removed after): `files` must keep their bytes, `scratch` may change; `links` (hard or symbolic) and `dirs` made
    for it; what it may write (`outputs`); where its standard output goes (`stdout`, a path; else read); and what it
    must do beyond the common contract: `exit` (the status), `says` (texts the error output must hold; a tuple is a
    choice of texts), `within` (seconds), `work` (refused fast, naming the work, or finished). A `slow` case may
    take up to WORK_TIMEOUT_S: `--short` takes few of them."""

    def __init__(self, label, argv, files=None, scratch=None, links=(), dirs=(), outputs=(), stdout=None, exit=None,
                 says=(), within=None, work=False, slow=False):
        self.label, self.argv = label, argv
        self.files = {path: body.encode() if isinstance(body, str) else body for path, body in (files or {}).items()}
        self.scratch = {path: body.encode() if isinstance(body, str) else body
                        for path, body in (scratch or {}).items()}
        self.links, self.dirs, self.outputs, self.stdout = list(links), list(dirs), set(outputs), stdout
        self.exit, self.says, self.within, self.work, self.slow = exit, tuple(says), within, work, slow or work


# Maneuver and scenario files: numbers, lines, structure, size.

TOML_NUMBER = re.compile(
    r"([A-Za-z_][A-Za-z0-9_]*)(\s*=\s*)([-+]?[0-9][0-9_]*(?:\.[0-9_]+)?(?:[eE][-+]?[0-9_]+)?)(?=\s*(?:[,}\]]|$))")
TOML_VALUES = [("zero", "0.0"), ("negative", None), ("nan", "nan"), ("-nan", "-nan"), ("inf", "inf"),
               ("-inf", "-inf"), ("huge", "1e300"), ("-huge", "-1e300"), ("tiny", "1e-300"), ("string", '"x"'),
               ("bool", "true"), ("array", "[1.0]"), ("table", "{}")]


def code_end(line):
    """Where the line's comment starts (a `#` outside a string), or its length."""
    i, quote = 0, None
    while i < len(line):
        ch = line[i]
        if quote:
            if ch == "\\" and quote == '"':
                i += 1
            elif ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch == "#":
            return i
        i += 1
    return len(line)


def toml_text_cases(text):
    """(label, file text) pairs of a TOML file: each `key = number` (in inline tables too; not in multi-line strings)
    set to each of TOML_VALUES, and each line that is not blank or a comment deleted and duplicated."""
    lines = text.split("\n")
    in_string = False
    for i, line in enumerate(lines):
        touches_string = in_string or '"""' in line or "'''" in line
        if (line.count('"""') + line.count("'''")) % 2:
            in_string = not in_string
        if touches_string:
            continue
        code = line[:code_end(line)]
        for m in TOML_NUMBER.finditer(code):
            key, value = m.group(1), m.group(3)
            for label, new in TOML_VALUES:
                if new is None:
                    new = value[1:] if value.startswith("-") else "-" + value.lstrip("+")
                mutated = list(lines)
                mutated[i] = line[:m.start(3)] + new + line[m.end(3):]
                yield f"{key}@{i + 1}={label}", "\n".join(mutated)
    for i, line in enumerate(lines):
        if not line.strip() or line.strip().startswith("#"):
            continue
        yield f"line {i + 1} deleted", "\n".join(lines[:i] + lines[i + 1:])
        yield f"line {i + 1} duplicated", "\n".join(lines[:i + 1] + lines[i:])


def toml_key(key):
    """A key as TOML writes it."""
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key, ensure_ascii=False)


def toml_value(value):
    """A value as TOML writes it, tables inline."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        if not value:
            return "{}"
        return "{ " + ", ".join(f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(value)


def toml_text(doc):
    """A parsed TOML file written back, one line per top-level key, every table inline."""
    return "".join(f"{toml_key(k)} = {toml_value(v)}\n" for k, v in doc.items())


def tables(value, path=()):
    """(path, node) of every table below the top of a parsed file, and of every array of tables."""
    if isinstance(value, dict):
        if path:
            yield path, value
        for key, v in value.items():
            yield from tables(v, path + (key,))
    elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        yield path, value
        for i, v in enumerate(value):
            yield from tables(v, path + (i,))


def leaves(value, path=()):
    """(path, value) of every string and boolean of a parsed file."""
    if isinstance(value, dict):
        for key, v in value.items():
            yield from leaves(v, path + (key,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from leaves(v, path + (i,))
    elif isinstance(value, (str, bool)):
        yield path, value


def replaced(doc, path, new):
    """A copy of `doc` with the node at `path` set to `new`."""
    out = copy.deepcopy(doc)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = new
    return out


def as_array(table):
    """A table's values in order, its tables arrays too."""
    return [as_array(v) if isinstance(v, dict) else v for v in table.values()]


def spelled(path):
    """A path as the binary names a field: `step[2].when.yaw_rate_steady`."""
    out = ""
    for key in path:
        out += f"[{key}]" if isinstance(key, int) else (f".{key}" if out else key)
    return out


def field_name(path):
    """The last key of a path: what the message must name."""
    return next(key for key in reversed(path) if isinstance(key, str))


def structure_cases(doc, top):
    """(label, file text, required) triples of structural mutations of a parsed maneuver or scenario file whose
    maneuver table is at `top` (() or ("maneuver",)); `required` is a dict of Case's keywords."""
    takes_table = lambda path: dict(exit=2, says=[(TAKES_A_TABLE, "or a table") if "ghost" in path
                                                  else TAKES_A_TABLE, field_name(path)])
    names = lambda key: dict(exit=2, says=[key])
    yield "written back inline", toml_text(doc), dict(exit=0)
    for path, node in tables(doc):
        where = spelled(path)
        if isinstance(node, dict):
            for label, array in [("its values", as_array(node)), ("[]", []), ("[1.0]", [1.0])]:
                yield f"{where} = array of {label}", toml_text(replaced(doc, path, array)), takes_table(path)
            for label, scalar in [("1.0", 1.0), ('"x"', "x")]:
                yield f"{where} = {label}", toml_text(replaced(doc, path, scalar)), {}
            yield f"{where}.{BOGUS} (unknown)", toml_text(replaced(doc, path, {**node, BOGUS: 1.0})), names(BOGUS)
            if path[-1] == "when":
                extra = next(k for k in ("time_s", "after_s") if k not in node)
                yield (f"{where} with a second condition {extra}", toml_text(replaced(doc, path, {**node, extra: 1.0})),
                       names(extra))
        else:
            yield f"{where} = its tables as arrays", toml_text(replaced(doc, path, [as_array(t) for t in node])), \
                takes_table(path)
            yield f"{where}[0] as an array", toml_text(replaced(doc, path + (0,), as_array(node[0]))), \
                takes_table(path)
            for label, other in [("[]", []), ("{}", {}), ("1.0", 1.0)]:
                yield f"{where} = {label}", toml_text(replaced(doc, path, other)), {}
    yield f"{BOGUS} (unknown) at the top", toml_text({**doc, BOGUS: 1.0}), names(BOGUS)
    maneuver = doc
    for key in top:
        maneuver = maneuver[key]
    at = lambda *keys: top + keys
    shapes = [(("initial",), [0.3, 50.0, 45.0]), (("autopilot",), [True, True]),
              (("vehicle",), ["remus100-trakht2019"]), (("autopilot",), {"gains": [1.0]}),
              (("step",), [["turn", {"time_s": 0.0}, 10.0]])]
    for keys, value in shapes:
        path = at(*keys) if not isinstance(value, dict) else at(*keys, "gains")
        yield (f"{spelled(at(*keys))} = {toml_value(value)}", toml_text(replaced(doc, at(*keys), value)),
               takes_table(path))
    steps = maneuver.get("step")
    if isinstance(steps, list) and steps:
        path = at("step", len(steps) - 1, "when")
        yield (f"{spelled(path)} = {{ yaw_rate_steady = [0.01, 5.0] }}",
               toml_text(replaced(doc, path, {"yaw_rate_steady": [0.01, 5.0]})),
               takes_table(path + ("yaw_rate_steady",)))
    for key in ("initial", "vehicle", "autopilot"):
        if key not in maneuver:
            yield (f"{spelled(at(key))}.{BOGUS} (unknown, the table added)",
                   toml_text(replaced(doc, at(key), {BOGUS: 1.0})), names(BOGUS))
    if "gains" not in maneuver.get("autopilot", {}):
        yield (f"{spelled(at('autopilot', 'gains'))}.{BOGUS} (unknown, the table added)",
               toml_text(replaced(doc, at("autopilot"), {**maneuver.get("autopilot", {}), "gains": {BOGUS: 1.0}})),
               names(BOGUS))
    for path, value in leaves(doc):
        others = [("1.0", 1.0), ("[]", [])] if isinstance(value, str) else [('"yes"', "yes"), ("1", 1)]
        for label, other in others:
            yield f"{spelled(path)} = {label}", toml_text(replaced(doc, path, other)), {}


def maneuver_sources(printed):
    """(name, text, top) of the maneuver and scenario files mutated: the shipped ones and the printed ones."""
    for directory, kind, top in [(MANEUVERS, "maneuver", ()), (SCENARIOS, "scenario", ("maneuver",))]:
        for name in sorted(os.listdir(directory)):
            if name.endswith(".toml"):
                with open(os.path.join(directory, name)) as f:
                    yield f"{kind} {name}", f.read(), top
    for name, text in printed.items():
        yield name, text, ()


def maneuver_file_cases(printed):
    """Cases of mutated maneuver and scenario files, each run by `dorsal run FILE --json`."""
    seen = set()
    n = 0
    for source, text, top in maneuver_sources(printed):
        mutations = [(label, body, {}) for label, body in toml_text_cases(text)]
        mutations += list(structure_cases(tomllib.loads(text), top))
        for label, body, required in mutations:
            if body in seen:
                continue
            seen.add(body)
            name = f"s{n}.toml"
            n += 1
            yield Case(f"{source}: {label}", ["run", name, "--json"], files={name: body}, **required)


def vehicle_structure_cases(text):
    """Cases of the vehicle file's tables written as arrays (`dorsal coeffs --vehicle FILE --json`)."""
    doc = tomllib.loads(text)
    bodies = [("written back inline", toml_text(doc), dict(exit=0))]
    for path, node in tables(doc):
        if isinstance(node, dict):
            for label, array in [("its values", as_array(node)), ("[]", [])]:
                bodies.append((f"{spelled(path)} = array of {label}", toml_text(replaced(doc, path, array)),
                               dict(exit=2, says=[TAKES_A_TABLE, field_name(path)])))
    for i, (label, body, required) in enumerate(bodies):
        name = f"t{i}.toml"
        yield Case(f"vehicle file: {label} coeffs", ["coeffs", "--vehicle", name, "--json"], files={name: body},
                   **required)


def huge_cases(vehicle):
    """Cases of huge files: refused, fast (and 10,000 steps, the limit, and 4 MB, which may run)."""
    with open(os.path.join(MANEUVERS, "zigzag-10-10.toml")) as f:
        zigzag = f.read()
    with open(os.path.join(SCENARIOS, "zigzag-overshoot.toml")) as f:
        scenario = f.read()
    head = 'name = "huge"\ndof = 3\nduration_s = 10.0\n'
    step = '\n[[step]]\nwhen = { after_s = 0.001 }\nrudder_deg = 10.0\n'
    pad = lambda size: ("# " + "x" * 77 + "\n") * (size // 80 + 1)
    refused = dict(exit=2, within=HUGE_S)
    naming = lambda preset: re.sub(r'preset = "[^"]*"', f'preset = "{preset}"', zigzag)
    yield Case("maneuver of 10,001 steps", ["run", "h.toml", "--json"], files={"h.toml": head + step * 10001},
               says=["step"], **refused)
    yield Case("5 MB maneuver (a comment)", ["run", "h.toml", "--json"], files={"h.toml": zigzag + pad(BIG)},
               **refused)
    yield Case("5 MB maneuver (one label)", ["run", "h.toml", "--json"],
               files={"h.toml": zigzag.replace('label = "execute"', 'label = "' + "x" * BIG + '"')}, **refused)
    yield Case("5 MB maneuver (steps)", ["run", "h.toml", "--json"],
               files={"h.toml": head + step * (BIG // len(step) + 1)}, **refused)
    yield Case("5 MB scenario (the caption)", ["run", "h.toml", "--json"],
               files={"h.toml": scenario.replace('caption = """', 'caption = """' + "x" * BIG)}, **refused)
    yield Case("5 MB vehicle file named by a maneuver", ["run", "h.toml", "--json"],
               files={"h.toml": naming("big.toml"), "big.toml": vehicle + pad(BIG)}, **refused)
    yield Case("5 MB --vehicle file", ["turn", "--rudder", "10", "--vehicle", "big.toml", "--json"],
               files={"big.toml": vehicle + pad(BIG)}, **refused)
    yield Case("5 MB --uncertainty file", ["uncertainty", "--samples", "2", "--maneuver", "stability",
                                           "--uncertainty", "big.toml", "--json"],
               files={"big.toml": vehicle + pad(BIG)}, **refused)
    yield Case("4 MB maneuver (a comment, under the limit)", ["run", "h.toml", "--json"],
               files={"h.toml": zigzag + pad(4_000_000)})
    yield Case("maneuver of 10,000 steps (the limit)", ["run", "h.toml", "--json"], slow=True,
               files={"h.toml": head.replace("10.0", "7200.0") + 'sample_rate_hz = 1000.0\n' + step * 10000})


# Outputs aimed at inputs.

AIMED_MANEUVER = """name = "outputs aimed at inputs"
dof = 3
duration_s = 5.0
sample_rate_hz = 10.0

[vehicle]
preset = "{vehicle}"

[[step]]
when = {{ time_s = 0.0 }}
rudder_deg = 10.0
"""

AIMED_SCENARIO = """title = "outputs aimed at inputs"
caption = "A scenario naming two vehicle files."
ghost = { vehicle = { preset = "g.toml", dorsal_x_m = 0.15 } }

[maneuver]
""" + AIMED_MANEUVER.replace("[vehicle]", "[maneuver.vehicle]").replace("[[step]]", "[[maneuver.step]]").format(
    vehicle="v.toml")


def output_cases(vehicle, workdir):
    """Cases of --csv and --rrd naming an input: refused as the same file, the input kept."""
    uncertainty = vehicle[vehicle.index("[uncertainty]"):]
    files = {"v.toml": vehicle, "g.toml": vehicle, "u.toml": uncertainty, "m.toml": AIMED_MANEUVER.format(
        vehicle="v.toml"), "sub/m2.toml": AIMED_MANEUVER.format(vehicle="../v.toml"), "sc.toml": AIMED_SCENARIO}
    links = [("hard", "v.toml", "vlink.toml"), ("sym", "v.toml", "vsym.toml"), ("hard", "m.toml", "mlink.toml"),
             ("hard", "sc.toml", "sclink.toml")]
    same = dict(files=files, links=links, dirs=["sub"], exit=2, says=["the same file"])
    commands = [
        ("turn", ["turn", "--rudder", "10", "--duration", "5", "--sample-rate", "10"], ["--csv", "--rrd", "--mcap"]),
        ("zigzag", ["zigzag", "--sample-rate", "10"], ["--csv", "--rrd", "--mcap"]),
        ("sweep", ["sweep", "--rudder", "10", "--duration", "5", "--sample-rate", "1"], ["--csv", "--rrd", "--mcap"]),
        ("fmu", ["fmu"], ["--out"]),
        ("stability", ["stability"], ["--csv"]),
        ("sensitivity", ["sensitivity", "--maneuver", "stability"], ["--csv"]),
        ("uncertainty", ["uncertainty", "--samples", "2", "--maneuver", "stability"], ["--csv"]),
    ]
    spellings = lambda name: [("the same path", name), ("./", "./" + name), ("absolute", os.path.join(workdir, name)),
                              ("sub/../", "sub/../" + name)]
    for sub, argv, flags in commands:
        for flag in flags:
            for how, target in spellings("v.toml") + [("a hard link", "vlink.toml")]:
                yield Case(f"{sub} --vehicle v.toml {flag} {target if how != 'absolute' else '(absolute)'}",
                           argv + ["--vehicle", "v.toml", flag, target], **same)
            yield Case(f"{sub} --vehicle vsym.toml (a symbolic link) {flag} v.toml",
                       argv + ["--vehicle", "vsym.toml", flag, "v.toml"], **same)
    argv = ["uncertainty", "--samples", "2", "--maneuver", "stability", "--uncertainty", "u.toml"]
    for how, target in spellings("u.toml"):
        yield Case(f"uncertainty --uncertainty u.toml --csv {how}", argv + ["--csv", target], **same)
    for flag in ["--csv", "--rrd", "--mcap"]:
        for how, target in spellings("m.toml") + [("a hard link", "mlink.toml")]:
            yield Case(f"run m.toml {flag} the maneuver file ({how})", ["run", "m.toml", flag, target], **same)
        for how, target in spellings("v.toml") + [("a hard link", "vlink.toml")]:
            yield Case(f"run m.toml {flag} its vehicle file ({how})", ["run", "m.toml", flag, target], **same)
        yield Case(f"run sub/m2.toml (naming ../v.toml) {flag} v.toml", ["run", "sub/m2.toml", flag, "v.toml"],
                   **same)
        yield Case(f"run mlink.toml (a hard link) {flag} m.toml", ["run", "mlink.toml", flag, "m.toml"], **same)
        for how, target in spellings("sc.toml") + [("a hard link", "sclink.toml")]:
            yield Case(f"run sc.toml {flag} the scenario file ({how})", ["run", "sc.toml", flag, target], **same)
        yield Case(f"run sc.toml {flag} its maneuver's vehicle file", ["run", "sc.toml", flag, "v.toml"], **same)
        yield Case(f"run sc.toml {flag} its ghost's vehicle file", ["run", "sc.toml", flag, "g.toml"], **same)
    # A copy is another file: written (exit 0), the input kept.
    copy_of = dict(files=files, scratch={"vcopy.toml": vehicle}, exit=0)
    yield Case("turn --vehicle v.toml --csv vcopy.toml (a copy)", ["turn", "--rudder", "10", "--duration", "5",
                                                                  "--vehicle", "v.toml", "--csv", "vcopy.toml"],
               **copy_of)
    yield Case("run m.toml --csv vcopy.toml (a copy of its vehicle)", ["run", "m.toml", "--csv", "vcopy.toml"],
               **copy_of)

def fin_and_design_cases():
    """(label, argv) pairs of extreme planform, ventral-fin and `dorsal design` values (issue 31)."""
    for flag in ["--dorsal-span", "--dorsal-root-chord", "--dorsal-tip-chord", "--dorsal-sweep", "--ventral-x",
                 "--ventral-area", "--ventral-angle", "--ventral-span", "--ventral-tip-chord", "--ventral-sweep"]:
        for value in FLAG_VALUES:
            yield f"coeffs {flag}={value}", ["coeffs", flag, value, "--json"]
            yield f"turn 6-DOF {flag}={value}", ["turn", "--rudder", "10", "--dof", "6", "--duration", "5", flag,
                                                 value, "--ventral-linked" if "ventral" not in flag else "--json",
                                                 "--json"]
    for flag in ["--dorsal-span", "--dorsal-tip-chord", "--dorsal-sweep", "--ventral-area", "--ventral-sweep"]:
        for axis in ["0:1:0.5", "1e-300,1e300", "-1:1:1", "nan,1", "0.05:0.06:1e-9", ","]:
            yield f"sweep {flag} {axis}", ["sweep", "--rudder", "10", "--duration", "5", flag, axis]
    # Issue 32: missions at any sample rate, long surveys, another maneuver's single value in a sweep.
    for rate in ["1e-9", "0.01", "0.5", "1000", "1000.1"]:
        yield f"survey --sample-rate {rate}", ["survey", "--sample-rate", rate, "--json"]
    for flag in ["--lanes", "--length", "--spacing"]:
        for value in ["50", "5000", "5.0001", "1e300", "-1"]:
            many = ["--lanes", "50"] if flag != "--lanes" else []
            yield f"survey {flag}={value}", ["survey", flag, value, *many, "--json"]
    for maneuver, flag in [("survey", "--duration"), ("turn", "--spacing"), ("zigzag", "--after"),
                           ("pullout", "--switch")]:
        yield f"sweep {maneuver} {flag}", ["sweep", "--maneuver", maneuver, "--rudder", "10", flag, "20", "--count"]
    for flag in ["--budget", "--seed", "--rudder"]:
        for value in FLAG_VALUES:
            yield f"design {flag}={value}", ["design", "--minimize", "radius_m", "--vary", "dorsal-x=0:0.4",
                                             "--duration", "5", "--budget", "12", flag, value, "--json"]
    for vary in ["dorsal-x=0:0.4,dorsal-span=1e-300:1e300", "dorsal-sweep=-90:90", "dorsal-tip-chord=-1:1",
                 "ventral-x=-9:9", "dorsal-area=0:0", "dorsal-angle=-1e300:1e300", "x=0:1", ",", "dorsal-x=1:2:3"]:
        yield f"design --vary {vary}", ["design", "--minimize", "radius_m", "--vary", vary, "--duration", "5",
                                        "--budget", "20", "--json"]
    for constraint in ["radius_m<=0", "radius_m>=1e300", "drag_increase_pct<=-1", "nothing<=1", "radius_m<1"]:
        yield f"design --constraint {constraint}", ["design", "--minimize", "radius_m", "--vary", "dorsal-x=0:0.4",
                                                    "--duration", "5", "--budget", "12", "--constraint",
                                                    constraint, "--json"]


# Standard output on /dev/full.

SUBCOMMANDS = ["coeffs", "turn", "zigzag", "pullout", "spiral", "depth-change", "run", "stability", "tank", "trial",
               "identify", "sensitivity", "uncertainty", "sweep", "design", "report", "fmu"]
# Only in a build with the viewer (a headless build, `--no-default-features`, has neither).
VIEWER_SUBCOMMANDS = ["view", "screenshot"]


def stdout_cases(viewer):
    """Cases of every subcommand the binary has (`viewer`: its viewer subcommands too) writing to a full standard
    output: refused naming it."""
    zigzag = os.path.join(MANEUVERS, "zigzag-10-10.toml")
    scenario = os.path.join(SCENARIOS, "sign-of-yrdot.toml")
    argvs = [[], ["--help"], ["-h"], ["--version"], ["-V"], ["help"], ["help", "sweep"]]
    subcommands = SUBCOMMANDS + (VIEWER_SUBCOMMANDS if viewer else [])
    argvs += [[sub, flag] for sub in subcommands for flag in ["--help", "-h"]]
    argvs += [["coeffs"], ["coeffs", "--json"], ["turn", "--rudder", "10"], ["turn", "--rudder", "10", "--json"],
              ["turn", "--rudder", "10", "--compare"], ["turn", "--rudder", "10", "--dof", "6", "--duration", "5"],
              ["turn", "--rudder", "10", "--csv", "o.csv"]]
    for sub in [["zigzag"], ["pullout"], ["spiral", "--rudder", "20:-20:10", "--hold", "20"],
                ["depth-change", "--to", "20"], ["turn", "--rudder", "10"]]:
        argvs += [sub, sub + ["--json"], sub + ["--print-maneuver"]]
    argvs += [["run", zigzag], ["run", zigzag, "--json"], ["run", scenario], ["run", scenario, "--json"]]
    sweep = ["sweep", "--rudder", "5,10", "--duration", "5", "--sample-rate", "1"]
    argvs += [sweep, sweep + ["--csv", "-"], ["sweep", "--rudder", "5,10", "--sample-rate", "1", "--maneuver", "zigzag"]]
    for sub in [["stability"], ["stability", "--speed", "1:2:0.5"], ["sensitivity", "--maneuver", "stability"],
                ["uncertainty", "--samples", "2", "--maneuver", "stability"]]:
        argvs += [sub, sub + ["--json"], sub + ["--csv", "-"]]
    argvs += [["sensitivity"]]
    design = ["design", "--minimize", "radius_m", "--vary", "dorsal-x=0:0.4", "--duration", "5", "--budget", "12"]
    argvs += [design, design + ["--json"]]
    seen = []
    for argv in argvs:
        if argv in seen:
            continue
        seen.append(argv)
        shown = " ".join(a.replace(ROOT + os.sep, "") for a in argv)
        yield Case(f"dorsal {shown} > /dev/full", argv, stdout="/dev/full", outputs=["o.csv"], exit=2,
                   says=["standard output"])


# Work large in time.

WORK = [
    ["sweep", "--rudder", "1:30:0.001", "--duration", "3600", "--sample-rate", "0.01"],
    ["sweep", "--rudder", "1:30:0.01", "--maneuver", "zigzag", "--switch", "179", "--switches", "100",
     "--sample-rate", "1000"],
    ["sweep", "--rudder", "1:30:0.001", "--maneuver", "zigzag", "--switch", "179", "--switches", "100",
     "--sample-rate", "0.01"],
    ["sweep", "--rudder", "10", "--maneuver", "zigzag", "--switch", "179", "--switches", "100", "--sample-rate",
     "1000"],
    ["sweep", "--rudder", "10", "--duration", "7200"],
    ["sweep", "--rudder", "10", "--dof", "6", "--duration", "3600"],
    ["sweep", "--rudder", "1:30:0.1", "--dof", "6", "--duration", "3600", "--sample-rate", "0.01"],
    ["sweep", "--rudder", "1:30:0.1", "--dorsal-angle", "-45:45:1", "--duration", "3600", "--sample-rate", "0.01"],
    ["sweep", "--rudder", "1:30:0.01", "--maneuver", "pullout", "--turn-duration", "3600", "--after", "3600",
     "--sample-rate", "0.01"],
    ["uncertainty", "--samples", "100000", "--maneuver", "zigzag", "--json"],
    ["stability", "--speed", "0.5:10:0.0001", "--json"],
    ["stability", "--speed", "0.01:10:0.0001", "--json"],  # no trim at 0.01 m/s
    ["stability", "--dorsal-x", "-0.5:0.5:0.01", "--dorsal-angle", "-45:45:0.1", "--json"],
]


def work_cases():
    """Cases of work large in time: refused fast, naming the work, or finished."""
    for argv in WORK:
        yield Case(" ".join(argv), argv, work=True)


# Running and judging.

def non_finite(value):
    """Whether a parsed JSON value holds a NaN/inf (as null or a float)."""
    if value is None:
        return True
    if isinstance(value, float):
        return not math.isfinite(value)
    if isinstance(value, dict):
        return any(non_finite(v) for k, v in value.items() if k not in ("radius_m", "radius_u_over_r_m", "advance_m", "transfer_m",
                                                                         "time_to_90_deg_s", "tactical_diameter_m",
                                                                         "settle_time_s", "rise_time_s",
                                                                         "max_depth_deviation_m", "max_pitch_deg",
                                                                         "depth_m", "period_s", "initial_turning_time_s",
                                                                         "linear_time_constant_s", "decay_time_constant_s",
                                                                         "yaw_rate_after_10s_deg_s"))
    if isinstance(value, list):
        return any(non_finite(v) for v in value)
    return False


def judge(argv, proc):
    """None if the run keeps the contract, else why not."""
    out, err = proc.stdout, proc.stderr
    if proc.returncode not in (0, 2):
        return f"exit {proc.returncode}"
    if "panicked" in err or "RUST_BACKTRACE" in err:
        return "panic"
    if proc.returncode == 2:
        if not err.strip().startswith("error") and "Usage" not in err:
            return f"exit 2 without an error line: {err[:200]!r}"
        return None
    if "--json" in argv and out.strip():
        try:
            value = json.loads(out)
        except json.JSONDecodeError as e:
            return f"bad JSON: {e}"
        objects = value if isinstance(value, list) else [value]
        for obj in objects:
            if argv[0] == "coeffs" and non_finite({k: v for k, v in obj.items() if k != "overridden"}):
                return "non-finite coefficient"
            if argv[0] == "turn":
                if non_finite(obj):
                    return "non-finite turn metric"
                speed = obj.get("speed_m_s")
                if not (isinstance(speed, float) and 0.0 < speed < 20.0):
                    return f"insane speed {speed}"
            if argv[0] == "run" and non_finite({k: obj[k] for k in ("end_time_s", "final") if k in obj}):
                return "non-finite run state"
    if re.search(r"\b(NaN|nan|inf)\b", out) and argv[0] not in ("sweep",):
        return "NaN/inf in the output"
    return None


def first_line(text):
    """A message's first line, and its last where it has more (a TOML parse error's reason), for a report."""
    lines = [line.strip() for line in text.strip().split("\n")]
    if not lines[0]:
        return "(nothing)"
    return lines[0][:300] + (f" … {lines[-1][:200]}" if len(lines) > 1 else "")


def judge_required(case, proc, elapsed):
    """None if the run does what its case requires beyond the common contract, else why not."""
    if case.work:
        if proc.returncode == 2 and elapsed > WORK_REFUSE_S:
            return f"refused only after {elapsed:.1f} s (at most {WORK_REFUSE_S} s): {first_line(proc.stderr)!r}"
        if proc.returncode == 2 and not re.search(r"[0-9]", proc.stderr):
            return f"refused without the projected work: {first_line(proc.stderr)!r}"
        return None
    if case.exit is not None and proc.returncode != case.exit:
        return f"exit {proc.returncode}, {case.exit} required: {first_line(proc.stderr)!r}"
    for want in case.says:
        choices = want if isinstance(want, tuple) else (want,)
        if not any(choice in proc.stderr for choice in choices):
            return f"the message lacks {' or '.join(map(repr, choices))}: {first_line(proc.stderr)!r}"
    if case.within is not None and elapsed > case.within:
        return f"took {elapsed:.2f} s (at most {case.within} s)"
    return None


def run(dorsal, argv, workdir, stdout=None, timeout=TIMEOUT_S):
    """(the finished process, or None when it ran past `timeout`; the seconds it took; what it said on stderr
    before it was stopped). A run past its time is sent SIGTERM (dorsal then removes its unfinished outputs),
    SIGKILL 10 s later."""
    sink = open(stdout, "w") if stdout else subprocess.PIPE
    start = time.monotonic()
    try:
        proc = subprocess.Popen([dorsal] + argv, stdin=subprocess.DEVNULL, stdout=sink, stderr=subprocess.PIPE,
                                text=True, errors="replace", cwd=workdir)
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGTERM)
            try:
                _, err = proc.communicate(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                _, err = proc.communicate()
            return None, time.monotonic() - start, err or ""
    finally:
        if stdout:
            sink.close()
    return subprocess.CompletedProcess(argv, proc.returncode, out or "", err or ""), time.monotonic() - start, err or ""


def ancestors(path):
    """A relative path's folders, innermost last."""
    parts = path.split("/")[:-1]
    return ["/".join(parts[:i + 1]) for i in range(len(parts))]


def prepare(case, workdir):
    """Makes a case's folders, files and links in the work directory; returns the relative paths made."""
    made = set()
    for folder in case.dirs:
        os.makedirs(os.path.join(workdir, folder), exist_ok=True)
        made.update(ancestors(folder + "/x"))
    for path, body in list(case.files.items()) + list(case.scratch.items()):
        full = os.path.join(workdir, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "wb") as f:
            f.write(body)
        made.add(path)
        made.update(ancestors(path))
    for kind, target, link in case.links:
        full = os.path.join(workdir, link)
        if kind == "hard":
            os.link(os.path.join(workdir, target), full)
        else:
            os.symlink(target, full)
        made.add(link)
    return made


def found(workdir):
    """Every file, link and folder under the work directory, relative."""
    paths = set()
    for folder, dirs, names in os.walk(workdir):
        rel = os.path.relpath(folder, workdir)
        for name in dirs + names:
            paths.add(name if rel == "." else f"{rel}/{name}")
    return paths


def execute(dorsal, case, workdir, keep):
    """Runs one case: makes its files, runs it, judges it, checks its inputs and the work directory, and empties
    it; returns the failures."""
    made = prepare(case, workdir)
    proc, elapsed, said = run(dorsal, case.argv, workdir, case.stdout, WORK_TIMEOUT_S if case.work else TIMEOUT_S)
    if proc is None:
        # A long run within the bounds says its projected time before it starts: announced, it is no hang.
        announced = case.work and "projected" in said
        why = None if announced else (f"still running after {WORK_TIMEOUT_S} s: neither refused, announced nor "
                                      "finished" if case.work else "hang (timeout)")
    else:
        why = judge(case.argv, proc) or judge_required(case, proc, elapsed)
    failures = [f"{case.label}: {why}"] if why else []
    inputs = dict(case.files)
    inputs.update({link: case.files[target] for kind, target, link in case.links if target in case.files})
    for path, body in inputs.items():
        try:
            with open(os.path.join(workdir, path), "rb") as f:
                now = f.read()
        except OSError:
            now = None
        if now != body:
            failures.append(f"{case.label}: the input {path} was {'removed' if now is None else 'changed'}")
    stray = sorted(found(workdir) - made - case.outputs)
    if stray:
        failures.append(f"{case.label}: stray files {stray}")
    if failures and keep:
        folder = os.path.join(keep, re.sub(r"[^A-Za-z0-9._-]+", "_", case.label)[:120])
        os.makedirs(folder, exist_ok=True)
        for path, body in list(case.files.items()) + list(case.scratch.items()):
            os.makedirs(os.path.dirname(os.path.join(folder, path)), exist_ok=True)
            with open(os.path.join(folder, path), "wb") as f:
                f.write(body)
        with open(os.path.join(folder, "argv.json"), "w") as f:
            json.dump(case.argv, f)
    for name in os.listdir(workdir):
        full = os.path.join(workdir, name)
        if os.path.isdir(full) and not os.path.islink(full):
            shutil.rmtree(full)
        else:
            os.unlink(full)
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--dorsal", default=os.path.join(ROOT, "target", "release", "dorsal"))
    parser.add_argument("--short", type=int, default=0, help="run a seeded sample of this many cases")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--keep", help="copy the files of each failing case to this folder")
    args = parser.parse_args()
    # The runs work in a temporary directory: resolve the binary first.
    args.dorsal = os.path.abspath(args.dorsal)
    keep = os.path.abspath(args.keep) if args.keep else None
    rng = random.Random(args.seed)
    started = time.monotonic()
    text = open(PRESET).read()
    failures = []
    with tempfile.TemporaryDirectory() as workdir:
        printed = {}
        for name, argv in [("printed zigzag", ["zigzag", "--print-maneuver"]),
                           ("printed depth-change --to 20", ["depth-change", "--to", "20", "--print-maneuver"])]:
            proc, _, _ = run(args.dorsal, argv, workdir)
            if proc is None or proc.returncode != 0:
                failures.append(f"{name}: cannot print it: {first_line(proc.stderr) if proc else 'hang'}")
            else:
                printed[name] = proc.stdout
        all_runs = []
        for i, (label, body) in enumerate(vehicle_cases(text, rng)):
            name = f"m{i}.toml"
            path = os.path.join(workdir, name)
            all_runs.append(Case(label + " coeffs", ["coeffs", "--vehicle", path, "--json"], files={name: body}))
            all_runs.append(Case(label + " turn", ["turn", "--rudder", "10", "--vehicle", path, "--json"],
                                 files={name: body}))
        all_runs += [Case(label, argv, outputs=["o.fmu"] if argv[0] == "fmu" else ()) for label, argv in flag_cases()]
        all_runs += [Case(label, argv) for label, argv in tank_and_trial_cases()]
        all_runs += [Case(label, argv) for label, argv in fin_and_design_cases()]
        all_runs += list(identify_cases(rng))
        all_runs += list(maneuver_file_cases(printed))
        all_runs += list(vehicle_structure_cases(text))
        all_runs += list(huge_cases(text))
        all_runs += list(output_cases(text, workdir))
        if os.path.exists("/dev/full"):
            listed = subprocess.run([args.dorsal, "--help"], capture_output=True, text=True).stdout
            all_runs += list(stdout_cases(viewer="screenshot" in listed))
        all_runs += list(work_cases())
        if args.short:
            slow = [case for case in all_runs if case.slow]
            fast = [case for case in all_runs if not case.slow]
            n_slow = min(len(slow), max(1, args.short // SLOW_PER), args.short)
            all_runs = rng.sample(fast, min(args.short - n_slow, len(fast))) + rng.sample(slow, n_slow)
        for case in all_runs:
            failures += execute(args.dorsal, case, workdir, keep)
    print(f"mutation campaign: {len(all_runs)} runs, {len(failures)} failures, {time.monotonic() - started:.0f} s")
    for failure in failures:
        print("  " + failure)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
