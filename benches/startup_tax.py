"""The whole-process cost of `dorsal` commands against another build, as a user meets it (issue 29's start-up tax):
each case run N times by each binary, alternating old/new, pinned to one core; prints the medians of the wall times.

    python3 benches/startup_tax.py OLD_DORSAL NEW_DORSAL [N]

`e1b8781`'s 6-DOF turn is open loop, so the new binary's runs with `--no-autopilot`. Results: docs/performance.md.
"""
import os
import statistics
import subprocess
import sys
import time

CASES = {
    "65 s 3-DOF turn": (["turn", "--rudder", "10", "--json"], ["turn", "--rudder", "10", "--json"]),
    "65 s 6-DOF turn": (["turn", "--rudder", "10", "--dof", "6", "--json"],
                        ["turn", "--rudder", "10", "--dof", "6", "--no-autopilot", "--json"]),
    "1-h 3-DOF turn": (["turn", "--rudder", "10", "--duration", "3600", "--json"],
                       ["turn", "--rudder", "10", "--duration", "3600", "--json"]),
    "coeffs": (["coeffs"], ["coeffs"]),
    "--version": (["--version"], ["--version"]),
}


def main():
    old, new = sys.argv[1], sys.argv[2]
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 150
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {max(os.sched_getaffinity(0))})
    for name, (old_args, new_args) in CASES.items():
        times = {old: [], new: []}
        for i in range(n):
            order = [(old, old_args), (new, new_args)]
            for exe, args in order if i % 2 == 0 else reversed(order):
                start = time.perf_counter()
                subprocess.run([exe] + args, stdout=subprocess.DEVNULL, check=True)
                times[exe].append(time.perf_counter() - start)
        a, b = statistics.median(times[old]) * 1e3, statistics.median(times[new]) * 1e3
        print(f"{name:16} old {a:7.2f} ms  new {b:7.2f} ms  ratio {b / a:.3f}", flush=True)


if __name__ == "__main__":
    main()
