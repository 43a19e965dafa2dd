#!/usr/bin/env python3
"""The FMU checked with the tool its users use (FMPy), against dorsal's own runs (issue 34, docs/fmu.md).

    python3 .ci/check-fmu.py --dorsal target/debug/dorsal

1. `dorsal fmu` exports a 3-DOF and a 6-DOF FMU; FMPy's validation (the FMI 3.0 schema and its own checks) reports
   no problem.
2. `fmpy.simulate_fmu` runs a 65 s 10° turn at FMPy's default step and at 0.01, 0.1 and 1 s: at every
   communication point its heading is within 0.01° and its position within 1 mm of `dorsal turn`'s CSV.
3. A scripted rudder sequence with the fin erected mid-run (FMPy's input table, steps at the switches) equals
   `dorsal run` of the same program, 3-DOF and 6-DOF.
4. Bad input (a rudder beyond its limit, NaN, a step size <= 0, a parameter out of range) fails FMPy's run with the
   FMI error status, and the FMU's logged message names the variable; the host lives on.
Exit 1 on any failure.
"""

import argparse
import csv
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import fmpy
from fmpy.validation import validate_fmu

FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILURES.append(what)


def csv_of(dorsal, args):
    with tempfile.NamedTemporaryFile(suffix=".csv") as f:
        subprocess.run([dorsal, *args, "--csv", f.name], check=True, capture_output=True)
        rows = list(csv.DictReader(open(f.name)))
    return {round(float(r["time_s"]), 4): r for r in rows}


def worst(result, reference):
    """The largest heading (deg) and position (m) differences at the FMU's communication points."""
    heading, position, matched = 0.0, 0.0, 0
    for row in result:
        t = round(float(row["time"]), 4)
        ref = reference.get(t)
        if ref is None:
            continue
        matched += 1
        heading = max(heading, abs(row["heading_deg"] - float(ref["heading_deg"])))
        d = [row[k] - float(ref[k]) for k in ("x_m", "y_m", "z_m")]
        position = max(position, math.sqrt(sum(v * v for v in d)))
    return heading, position, matched


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--dorsal", default="target/debug/dorsal")
    dorsal = parser.parse_args().dorsal
    work = Path(tempfile.mkdtemp(prefix="dorsal-fmu-"))
    outputs = ["x_m", "y_m", "z_m", "heading_deg", "r_deg_s", "fin_fraction"]
    fmus = {}
    for dof in (3, 6):
        fmu = work / f"remus100-{dof}dof.fmu"
        subprocess.run([dorsal, "fmu", "--out", str(fmu), "--dof", str(dof)], check=True)
        fmus[dof] = fmu
        problems = validate_fmu(str(fmu))
        check(problems == [], f"{dof}-DOF FMU: FMPy's validation reports {problems or 'no problem'}")

    # 2. The 10° turn, at FMPy's default step (the description's 0.1 s) and at 0.01, 0.1, 1 s.
    for dof, fmu in fmus.items():
        for step in (None, 0.01, 0.1, 1.0):
            rate = 1.0 / (step or 0.1)
            reference = csv_of(dorsal, ["turn", "--rudder", "10", "--dof", str(dof), "--duration", "65",
                                        "--sample-rate", f"{rate:g}"])
            kwargs = {} if step is None else {"step_size": step, "output_interval": step}
            result = fmpy.simulate_fmu(str(fmu), stop_time=65, start_values={"rudder_deg": 10}, output=outputs,
                                       **kwargs)
            heading, position, matched = worst(result, reference)
            check(matched >= len(result) - 1 and heading < 0.01 and position < 1e-3,
                  f"{dof}-DOF 10° turn, step {step or 'default'}: {matched} points, heading within "
                  f"{heading:.2e}°, position within {position * 1e3:.3f} mm")

    # 3. A rudder sequence, the fin erected at 25 s.
    for dof, fmu in fmus.items():
        program = work / f"sequence-{dof}.toml"
        program.write_text(
            f'name = "rudder sequence, fin erected at 25 s"\ndof = {dof}\nduration_s = 60.0\n'
            'sample_rate_hz = 10.0\n[autopilot]\nheading_hold = false\n'
            '[[step]]\nwhen = { time_s = 0.0 }\nrudder_deg = 10.0\n'
            '[[step]]\nwhen = { time_s = 15.0 }\nrudder_deg = -15.0\n'
            '[[step]]\nwhen = { time_s = 25.0 }\ndorsal = "deploy"\n'
            '[[step]]\nwhen = { time_s = 40.0 }\nrudder_deg = 5.0\n')
        reference = csv_of(dorsal, ["run", str(program)])
        signal = np.array([(0.0, 10.0, False), (15.0, 10.0, False), (15.0, -15.0, False), (25.0, -15.0, False),
                           (25.0, -15.0, True), (40.0, -15.0, True), (40.0, 5.0, True), (60.0, 5.0, True)],
                          dtype=[("time", np.float64), ("rudder_deg", np.float64), ("dorsal_erected", np.bool_)])
        result = fmpy.simulate_fmu(str(fmu), stop_time=60, step_size=0.1, output_interval=0.1, input=signal,
                                   output=outputs)
        heading, position, matched = worst(result, reference)
        erected = result["fin_fraction"][-1]
        check(matched >= len(result) - 1 and heading < 0.01 and position < 1e-3 and erected == 1.0,
              f"{dof}-DOF rudder sequence, fin erected at 25 s: {matched} points, heading within {heading:.2e}°, "
              f"position within {position * 1e3:.3f} mm, fin fraction at the end {erected}")

    # 4. Bad input: FMPy's run fails with the FMI error status and the log names the variable.
    cases = [
        ("a rudder beyond its limit", {"rudder_deg": 99.0}, "rudder_deg"),
        ("a NaN rudder", {"rudder_deg": float("nan")}, "rudder_deg"),
        ("a tolerance out of range", {"tolerance": 0.5}, "tolerance"),
        ("a current too strong", {"current_speed_m_s": 10.0}, "current_speed_m_s"),
        ("a fin off the hull", {"dorsal_x_m": 5.0}, "dorsal_x_m"),
        ("a span of zero", {"dorsal_span_m": 0.0}, "dorsal_span_m"),
    ]
    for what, start, variable in cases:
        messages = []

        def logger(*args):  # FMI 3.0: (instanceEnvironment, status, category, message)
            message = args[-1]
            messages.append(message.decode() if isinstance(message, bytes) else str(message))

        try:
            fmpy.simulate_fmu(str(fmus[3]), stop_time=5, start_values=start, logger=logger)
            failed, error = False, ""
        except Exception as e:  # FMPy raises on an FMI error status
            failed, error = True, f"{type(e).__name__}: {e}"
        named = any(variable in m for m in messages) or variable in error
        check(failed and named, f"bad input, {what}: FMPy reports '{error[:70]}', the log names {variable}: "
                                f"{[m[:90] for m in messages][:1]}")

    # A step size <= 0 (and one NaN) given straight to fmi3DoStep through FMPy's FMU3Slave (simulate_fmu refuses
    # to take such a step itself).
    from fmpy.fmi3 import FMU3Slave
    description = fmpy.read_model_description(str(fmus[3]))
    unzipped = fmpy.extract(str(fmus[3]))
    for step in (0.0, -0.1, float("nan")):
        messages = []

        def logger(*args):
            messages.append(args[-1].decode())

        slave = FMU3Slave(guid=description.guid, unzipDirectory=unzipped,
                          modelIdentifier=description.coSimulation.modelIdentifier, instanceName="bad-step")
        slave.instantiate(logMessage=logger)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        try:
            slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=step)
            error = ""
        except Exception as e:
            error = f"{type(e).__name__}: {e}"
        slave.terminate()
        slave.freeInstance()
        check("status 3" in error and any("communicationStepSize" in m for m in messages),
              f"bad input, a step size of {step}: FMPy reports '{error}', the log: {messages[:1]}")

    print(f"\n{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
