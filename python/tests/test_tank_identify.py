"""The towing tank and identification from Python (issue 30, item 5): the tests' derivatives and readings as
arrays, a trial flown and identified with typed results, each equal to the command line's, and bad arguments
named."""

from __future__ import annotations

import numpy as np
import pytest

import dorsal

from test_api import cli, cli_json


def test_a_tank_test_gives_the_clis_derivatives_and_its_readings_as_arrays():
    sim = dorsal.Simulator(dorsal_x=0.15)
    report = sim.tank("pure-sway", cycles=2)
    cli_report = cli_json("tank", "pure-sway", "--dorsal-x", "0.15", "--cycles", "2")
    assert set(report["derivatives"]) == set(cli_report["derivatives"]) == {"Y_v", "N_v", "Yvdot", "Nvdot"}
    for name, d in report["derivatives"].items():
        assert d["value"] == pytest.approx(cli_report["derivatives"][name]["value"], rel=1e-12)
        assert abs(d["error_pct"]) < 2.0
    readings = report["readings"]
    assert isinstance(readings, dorsal.Table)
    assert readings.rows == 2 * 200
    # The PMM's sway: v = aω cos ωt, so the readings' v has the amplitude aω.
    a, w = report["amplitude_m"], 2 * np.pi * report["frequency_hz"]
    assert np.max(np.abs(readings["v_m_s"])) == pytest.approx(a * w, rel=1e-3)
    assert list(readings)[:3] == ["t_s", "condition", "X_n"]


def test_the_tank_tests_are_the_clis_catalogue():
    tests = dorsal.tank_tests()
    keys = [t["key"] for t in tests]
    assert keys[:2] == ["static-drift", "static-rudder"] and "pure-pitch" in keys
    help_text = cli("tank", "--help")
    assert all(k in help_text for k in keys)
    sim = dorsal.Simulator(dorsal_x=0.15)
    for t in tests:
        report = sim.tank(t["key"])
        assert ("amplitude_m" in report) == t["dynamic"]
        assert all(abs(d["error_pct"]) < 2 for d in report["derivatives"].values()), t["key"]


def test_a_trial_identified_in_python_is_the_clis_identification(tmp_path):
    sim = dorsal.Simulator()
    trial = sim.trial("3211", 0.05)
    assert trial.t[-1] == pytest.approx(300.0)
    found = dorsal.identify(trial, "linear", bootstrap=20)
    stability = sim.stability()["horizontal"]
    assert found["eigenvalues"].dtype == complex
    np.testing.assert_allclose(found["eigenvalues"].real, stability["eigenvalues"].real, rtol=0.05)
    assert found["A"].shape == (2, 2) and found["B"].shape == (2, 1)
    assert found["correlation"].shape == (8, 8)
    lo, hi = found["nomoto_K_per_s_interval"]
    assert lo <= found["nomoto_K_per_s"] <= hi
    # The same trial through files and the command line.
    path = tmp_path / "trial.csv"
    trial.save_csv(path)
    from_file = dorsal.identify(path, "linear", bootstrap=20)
    cli_found = cli_json("identify", str(path), "--model", "linear", "--bootstrap", "20")
    cli_eigenvalues = [e[0] for e in cli_found["eigenvalues"]]
    np.testing.assert_allclose(from_file["eigenvalues"].real, cli_eigenvalues, rtol=1e-12)
    # The table in memory is at full precision, the CSV at its printed digits: the same estimate within 1e-3.
    np.testing.assert_allclose(found["eigenvalues"].real, cli_eigenvalues, rtol=1e-3)
    # Columns under other names, mapped; a second trial scores the model.
    renamed = {("yaw" if k == "r_deg_s" else k): v for k, v in trial.table.items()}
    mapped = dorsal.identify(renamed, "nomoto1", columns={"r": "yaw:deg"}, bootstrap=0)
    assert mapped["nomoto_K_per_s"] == pytest.approx(
        dorsal.identify(trial, "nomoto1", bootstrap=0)["nomoto_K_per_s"], rel=1e-12
    )
    prbs = sim.trial("prbs", 0.05, step=2.0, duration=120.0)
    scored = dorsal.identify(trial, "nomoto2", bootstrap=0, validate=prbs)
    assert set(scored["validation"]["nrmse"]) == {"r", "psi"}
    assert "eigenvalues_interval" not in scored


@pytest.mark.parametrize(
    "call, kind, field",
    [
        (lambda s: s.tank("pure-surge"), dorsal.ParameterError, "test"),
        (lambda s: s.tank("pure-sway", frequency=0.0), dorsal.ParameterError, "frequency"),
        (lambda s: s.tank("static-drift", points=2), dorsal.ParameterError, "points"),
        (lambda s: s.tank("static-drift", convention="naval"), dorsal.ParameterError, "convention"),
        (lambda s: s.trial("3211", 40.0), dorsal.ParameterError, "amplitude"),
        (lambda s: s.trial("sine", 1.0), dorsal.ParameterError, "input"),
        (lambda s: s.trial("3211", 1.0, duration=5.0), dorsal.ParameterError, "duration"),
        (lambda s: dorsal.identify({"time_s": [0.0, 1.0]}, "linear"), dorsal.ParameterError, "record"),
        (lambda s: dorsal.identify(s.trial("3211", 0.05, duration=60.0), "arx"), dorsal.ParameterError, "model"),
        (lambda s: dorsal.identify(s.trial("3211", 0.05, duration=60.0), "linear", bootstrap=-1), dorsal.ParameterError, "bootstrap"),
        (lambda s: dorsal.identify(s.trial("3211", 0.05, duration=60.0), "linear", noise=3.0), dorsal.ParameterError, "noise"),
        (lambda s: dorsal.identify(s.trial("3211", 0.05, duration=60.0), "linear", columns={"rate": "r"}), dorsal.ParameterError, "columns"),
        (lambda s: dorsal.identify(42, "linear"), dorsal.ParameterError, "record"),
    ],
)
def test_bad_arguments_name_their_keyword(call, kind, field):
    with pytest.raises(kind) as raised:
        call(dorsal.Simulator())
    assert raised.value.field == field, str(raised.value)


def test_a_flat_rudder_excites_nothing():
    run = dorsal.Simulator().turn(0.0, duration=60.0)
    with pytest.raises(dorsal.ParameterError, match="the rudder does not excite the yaw dynamics"):
        dorsal.identify(run, "nomoto1", bootstrap=0)


def test_the_wave_test_is_the_clis_and_refuses_the_other_kinds_keywords():
    """``tank("waves")`` (issue 33) gives ``dorsal tank waves --json``'s amplitudes and its CSV's channels."""
    sim = dorsal.Simulator()
    report = sim.tank("waves", direction=90, depth=3)
    theirs = cli_json("tank", "waves", "--direction", "90", "--depth", "3")
    for key in ("froude_krylov_heave_n", "heave_force_amplitude_n", "pitch_moment_amplitude_nm", "wavenumber_rad_m"):
        assert report[key] == theirs[key], key
    k, volume = report["wavenumber_rad_m"], report["volume_m3"]
    assert report["froude_krylov_heave_n"] == pytest.approx(1025 * 9.81 * k * volume * 0.5 * np.exp(-3 * k), rel=1e-6)
    readings = report["readings"]
    assert list(readings)[:3] == ["time_s", "elevation_m", "froude_krylov_X_n"] and readings.rows == 121
    # The reference's check body, an exact spheroid with Lamb's added mass: 28.0 and 54.5 N per metre at 2 m, 6 s.
    spheroid = sim.tank("waves", height=2, spheroid=(0.8077, 0.0959))
    theirs = cli_json("tank", "waves", "--height", "2", "--spheroid", "0.8077,0.0959")
    assert theirs["spheroid_m"] == [0.8077, 0.0959]
    for key in ("froude_krylov_heave_n", "heave_force_amplitude_n", "pitch_moment_amplitude_nm", "volume_m3"):
        assert spheroid[key] == theirs[key], key
    assert spheroid["froude_krylov_heave_n"] == pytest.approx(28.0, abs=0.06)
    assert spheroid["heave_force_amplitude_n"] == pytest.approx(54.5, abs=0.1)
    for call, keyword in (
        (lambda: sim.tank("waves", spheroid=(0.1, 0.2)), "spheroid"),
        (lambda: sim.tank("waves", spheroid="0.8,0.1"), "spheroid"),
        (lambda: sim.tank("static-drift", spheroid=(0.8, 0.1)), "spheroid"),
        (lambda: sim.tank("waves", height=-1), "height"),
        (lambda: sim.tank("waves", depth=0.01), "depth"),
        (lambda: sim.tank("waves", speed=1.0), "speed"),
        (lambda: sim.tank("waves", points=5), "points"),
        (lambda: sim.tank("static-drift", period=6), "period"),
        (lambda: sim.tank("waves", period="6"), "period"),
    ):
        with pytest.raises(dorsal.ParameterError) as raised:
            call()
        assert raised.value.field == keyword, str(raised.value)
