"""Speed of the Python package (medians go to docs/performance.md): a turn on a held simulator and from the module
function (against criterion's Rust turn), a run's table, a 1,000-run sweep from Python against `dorsal sweep`, the Gymnasium environments' steps per
second, two threads against one, and the Python Vehicle Simulator's REMUS 100 on the same 65 s turn.

    python python/benches/bench.py --cli target/release/dorsal [--pvs PATH/TO/PythonVehicleSimulator/src]

A benchmark, not a test: it prints medians and asserts nothing."""

from __future__ import annotations

import argparse
import math
import statistics
import subprocess
import sys
import time

import numpy as np

import dorsal


def median_s(f, repeat: int) -> float:
    samples = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--cli", required=True, help="the dorsal binary (release)")
    p.add_argument("--pvs", help="the src/ folder of a Python Vehicle Simulator checkout")
    a = p.parse_args()

    # A 65 s 3-DOF turn on a held simulator (its models derived once), and from the module-level function (a
    # simulator kept for the vehicle): compare with criterion's `turn_65s_3dof` and
    # `turn_65s_3dof_held_simulator_from_keywords` (benches/simulation.rs) on the same machine.
    sim = dorsal.Simulator()
    held = median_s(lambda: sim.turn(10), 2000)
    module = median_s(lambda: dorsal.turn(10), 2000)
    print(f"sim.turn(10) on a held Simulator:    {held * 1e3:8.3f} ms")
    print(f"dorsal.turn(10):                     {module * 1e3:8.3f} ms")
    # The time history of a 600 s 6-DOF run as NumPy arrays (no text between).
    long = sim.turn(10, dof=6, duration=600)
    table = median_s(lambda: long._handle.table(), 50)
    print(f"table of a 600 s 6-DOF run:          {table * 1e3:8.3f} ms ({len(long.t)} samples)")

    axes = ["--rudder", "1:25:1", "--dorsal-x", "-0.3:0.35:0.05", "--dorsal-angle", "-10,0,10", "--sample-rate", "1"]
    n = int(subprocess.run([a.cli, "sweep", *axes, "--count"], capture_output=True, text=True).stdout)
    cli = median_s(lambda: subprocess.run([a.cli, "sweep", *axes], capture_output=True, check=True), 5)
    py = median_s(
        lambda: dorsal.sweep(rudder="1:25:1", dorsal_x="-0.3:0.35:0.05", dorsal_angle=[-10, 0, 10], sample_rate=1), 5
    )
    print(f"sweep of {n} turns: dorsal sweep {cli:.3f} s, dorsal.sweep {py:.3f} s ({100 * (py / cli - 1):+.1f} %)")

    # Two runs in a pool of two threads, warmed first (each thread keeps its last hull fit: a fresh thread derives
    # it again), against one run.
    from concurrent.futures import ThreadPoolExecutor

    def long_turn(_: object = None) -> None:
        dorsal.turn(10, dof=6, duration=1800, sample_rate=1)

    one = median_s(long_turn, 5)
    with ThreadPoolExecutor(2) as pool:
        list(pool.map(long_turn, range(4)))
        both = median_s(lambda: list(pool.map(long_turn, range(2))), 5)
    print(f"two 1800 s 6-DOF turns: one after the other {2 * one:.3f} s, in two threads {both:.3f} s ({both / (2 * one):.2f}×)")

    try:
        import gymnasium

        for env_id in ("dorsal/HeadingKeeping-v0", "dorsal/PathFollowing-v0", "dorsal/DepthKeeping-v0"):
            env = gymnasium.make(env_id).unwrapped
            env.reset(seed=0)
            action = np.zeros(env.action_space.shape, dtype=np.float32)

            def episode() -> None:
                env.reset(seed=0)
                for _ in range(600):
                    env.step(action)

            s = median_s(episode, 5)
            print(f"{env_id}: {600 / s:,.0f} steps/s (one core)")
        from dorsal.gym import HeadingKeepingVector

        vec = HeadingKeepingVector(16)
        vec.reset(seed=0)
        actions = np.zeros((16, 1))
        s = median_s(lambda: [vec.step(actions) for _ in range(100)], 5)
        print(f"HeadingKeepingVector(16): {16 * 100 / s:,.0f} steps/s")
    except ImportError:
        print("gymnasium not installed: environments not timed")

    if a.pvs:
        sys.path.insert(0, a.pvs)
        from python_vehicle_simulator.lib.gnc import attitudeEuler
        from python_vehicle_simulator.vehicles.remus100 import remus100

        def pvs_turn() -> None:
            v = remus100("stepInput")
            dt, steps = 0.02, 3250
            eta = np.array([0, 0, 10, 0, 0, 0], float)
            nu = np.array([1.4, 0, 0, 0, 0, 0], float)  # from the cruise, as dorsal's turn starts
            u_actual = v.u_actual.copy()
            u = np.array([math.radians(10.0), 0.0, 1525.0])
            for _ in range(steps):
                nu, u_actual = v.dynamics(eta, nu, u_actual, u, dt)
                eta = attitudeEuler(eta, nu, dt)

        pvs = median_s(pvs_turn, 5)
        ours = median_s(lambda: dorsal.turn(10, dof=6), 5)
        print(f"65 s 6-DOF turn: Python Vehicle Simulator {pvs:.3f} s, dorsal.turn(10, dof=6) {ours * 1e3:.2f} ms "
              f"({pvs / ours:,.0f}× faster)")


if __name__ == "__main__":
    main()
