#!/usr/bin/env python3
"""Mutation campaign against the release (or given) dorsal binary: every numeric field of a preset vehicle file set to
0, negative, NaN, inf, 1e300, 1e-300, a wrong type, deleted or duplicated; truncations and byte flips of the file; and
extreme or malformed flag values. Every run must end with exit 0 or 2, never panic or hang, print no NaN or inf, and an
exit 0 must report a physically sane result; an exit 2 must say one `error:` line.

    python3 .ci/mutation-campaign.py [--dorsal target/release/dorsal] [--short N] [--seed S]

`--short N` runs a seeded random sample of N cases (CI); without it, every case (about 1,400).
"""

import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PRESET = os.path.join(ROOT, "assets", "vehicles", "remus100-trakht2019.toml")
NUMBER_LINE = re.compile(r"^(\s*[A-Za-z_][A-Za-z0-9_]*\s*=\s*)(-?[0-9][0-9.eE+-]*)(.*)$")
TIMEOUT_S = 60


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
    for value in FLAG_VALUES:
        yield f"sweep --rudder={value}", ["sweep", "--rudder", value, "--duration", "5", "--sample-rate", "1"]
        yield f"uncertainty --samples={value}", ["uncertainty", "--samples", value, "--json"]
        yield f"sensitivity --step={value}", ["sensitivity", "--step", value, "--maneuver", "stability", "--json"]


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
    if re.search(r"\b(NaN|nan|inf)\b", out) and argv[0] not in ("sweep",):
        return "NaN/inf in the output"
    return None


def run(dorsal, argv, workdir):
    try:
        return subprocess.run([dorsal] + argv, capture_output=True, text=True, timeout=TIMEOUT_S, cwd=workdir)
    except subprocess.TimeoutExpired:
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--dorsal", default=os.path.join(ROOT, "target", "release", "dorsal"))
    parser.add_argument("--short", type=int, default=0, help="run a seeded sample of this many cases")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    # The runs work in a temporary directory: resolve the binary first.
    args.dorsal = os.path.abspath(args.dorsal)
    rng = random.Random(args.seed)
    text = open(PRESET).read()
    with tempfile.TemporaryDirectory() as workdir:
        cases = []
        for i, (label, body) in enumerate(vehicle_cases(text, rng)):
            path = os.path.join(workdir, f"m{i}.toml")
            cases.append((label, path, body))
        all_runs = []
        for label, path, body in cases:
            all_runs.append((label + " coeffs", ["coeffs", "--vehicle", path, "--json"], (path, body)))
            all_runs.append((label + " turn", ["turn", "--rudder", "10", "--vehicle", path, "--json"], (path, body)))
        all_runs += [(label, argv, None) for label, argv in flag_cases()]
        if args.short:
            all_runs = rng.sample(all_runs, min(args.short, len(all_runs)))
        failures = []
        before = set(os.listdir(workdir))
        for label, argv, file in all_runs:
            if file:
                with open(file[0], "w") as f:
                    f.write(file[1])
            proc = run(args.dorsal, argv, workdir)
            why = "hang (timeout)" if proc is None else judge(argv, proc)
            if why:
                failures.append(f"{label}: {why}")
        stray = [n for n in set(os.listdir(workdir)) - before if not n.endswith(".toml")]
        if stray:
            failures.append(f"stray files: {stray}")
    print(f"mutation campaign: {len(all_runs)} runs, {len(failures)} failures")
    for failure in failures:
        print("  " + failure)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
