"""The Python API against the command line: every function's result equals what the `dorsal` binary prints for the
same flags; errors name the keyword; runs release the GIL and pickle."""

from __future__ import annotations

import csv
import io
import json
import os
import pickle
import re
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import dorsal

ROOT = Path(__file__).resolve().parents[2]


def cli_binary() -> str:
    """The `dorsal` binary to compare with: $DORSAL_CLI, else the repository's debug or release build."""
    given = os.environ.get("DORSAL_CLI")
    if given:
        return given
    for profile in ("debug", "release"):
        path = ROOT / "target" / profile / "dorsal"
        if path.exists():
            return str(path)
    pytest.fail("no dorsal binary: build it (cargo build) or set DORSAL_CLI")


def cli(*args: str) -> str:
    out = subprocess.run([cli_binary(), *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def cli_json(*args: str):
    return json.loads(cli(*args, "--json"))


def test_the_readme_line_prints_the_clis_overshoots():
    run = dorsal.zigzag(rudder=10, switch=10)
    assert run.metrics["overshoot_deg"] == cli_json("zigzag", "--rudder", "10", "--switch", "10")["overshoot_deg"]


@pytest.mark.parametrize(
    "call, args",
    [
        (lambda: dorsal.turn(rudder=10, dorsal_x=0.15, dorsal_angle=-10), ["turn", "--rudder", "10", "--dorsal-x", "0.15", "--dorsal-angle", "-10"]),
        (lambda: dorsal.turn(20, dof=6, duration=40, sample_rate=10), ["turn", "--rudder", "20", "--dof", "6", "--duration", "40", "--sample-rate", "10"]),
        (lambda: dorsal.turn(10, current=(0.3, 90)), ["turn", "--rudder", "10", "--current", "0.3@90"]),
        (lambda: dorsal.turn(10, dof=6, waves="height=1,period=6,direction=90"), ["turn", "--rudder", "10", "--dof", "6", "--waves", "height=1,period=6,direction=90"]),
        (lambda: dorsal.sweep(rudder=[5, 10], waves="spectrum=jonswap,hs=0.5,tp=7"), None),
        (lambda: dorsal.zigzag(20, 20, vehicle="remus100-trakht2019-published"), ["zigzag", "--rudder", "20", "--switch", "20", "--vehicle", "remus100-trakht2019-published"]),
        (lambda: dorsal.pullout(rudder=15, after=30), ["pullout", "--rudder", "15", "--after", "30"]),
        (lambda: dorsal.spiral(rudder=[10, 0, -10], hold=20), ["spiral", "--rudder", "10,0,-10", "--hold", "20"]),
        (lambda: dorsal.depth_change(15, from_=10, duration=40), ["depth-change", "--to", "15", "--from", "10", "--duration", "40"]),
        (lambda: dorsal.survey(lanes=2, length=60, fin="turns", dorsal_x=0.15), ["survey", "--lanes", "2", "--length", "60", "--fin", "turns", "--dorsal-x", "0.15"]),
    ],
)
def test_every_maneuver_returns_the_clis_json(call, args):
    if args is None:
        # A sweep in waves: its rows differ from the calm sweep's.
        calm, wavy = dorsal.sweep(rudder=[5, 10]).to_pandas(), call().to_pandas()
        assert list(calm.columns) == list(wavy.columns) and not calm.equals(wavy)
        return
    assert call().metrics == cli_json(*args)


def test_a_runs_table_is_the_clis_csv(tmp_path):
    run = dorsal.turn(rudder=10, dorsal_x=0.15, duration=20, sample_rate=5)
    path = tmp_path / "cli.csv"
    cli("turn", "--rudder", "10", "--dorsal-x", "0.15", "--duration", "20", "--sample-rate", "5", "--csv", str(path))
    rows = list(csv.reader(path.open()))
    assert list(run.table) == rows[0]
    # The table holds the run's numbers at full precision; the CSV rounds each column to its decimals.
    decimals = {"time_s": 4, "fin_fraction": 4, "rudder_deg": None, "dorsal_deg": None}
    for k, name in enumerate(rows[0]):
        column = np.array([float(r[k]) if r[k] else np.nan for r in rows[1:]])
        d = decimals.get(name, 6)
        if d is None:
            np.testing.assert_array_equal(run.table[name], column, err_msg=name)
        else:
            np.testing.assert_allclose(run.table[name], column, rtol=0, atol=0.5 * 10.0**-d * (1 + 1e-9), err_msg=name)
    assert np.any(run.table["x_m"] != np.round(run.table["x_m"], 6)), "the table is not rounded"
    assert run.t is run.table["time_s"] and run.t[-1] == 20.0
    assert run.ended_by == "duration" and run.end_time_s == 20.0
    # save_csv writes the same file as --csv.
    run.save_csv(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == path.read_bytes()


def test_events_companion_runs_and_recordings(tmp_path):
    run = dorsal.pullout(rudder=10, sample_rate=5)
    assert [r.label for r in run.runs][0] == run.label and len(run.runs) == 2
    assert any("release" in label or "rudder" in label for _, label in run.events), run.events
    z = dorsal.zigzag(sample_rate=5)
    assert z.ended_by == "stop" and len(z.events) >= 4
    if dorsal._dorsal.HAS_RRD:
        z.save_rrd(tmp_path / "z.rrd")
        assert (tmp_path / "z.rrd").read_bytes()[:4] == b"RRF2"
        # The MCAP log: its magic, and (where the reader is installed) its poses are the run's samples.
        z.save_mcap(tmp_path / "z.mcap")
        assert (tmp_path / "z.mcap").read_bytes()[:8] == b"\x89MCAP0\r\n"
        mcap_reader = pytest.importorskip("mcap.reader")
        decoder = pytest.importorskip("mcap_ros2.decoder")
        with open(tmp_path / "z.mcap", "rb") as f:
            reader = mcap_reader.make_reader(f, decoder_factories=[decoder.DecoderFactory()])
            x = [m.pose.position.x for _, _, _, m in reader.iter_decoded_messages(topics=["/pose"])]
        assert np.allclose(x, z.table["x_m"], atol=1e-12) and len(x) == len(z.t)
    else:
        # The default build has no recording stack: it says how to get one and writes nothing. CI builds with it.
        assert not os.environ.get("DORSAL_REQUIRE_RRD"), "built without the rrd feature"
        with pytest.raises(dorsal.DorsalError, match="--features rrd"):
            z.save_rrd(tmp_path / "z.rrd")
        with pytest.raises(dorsal.DorsalError, match="--features rrd"):
            z.save_mcap(tmp_path / "z.mcap")
        assert not (tmp_path / "z.rrd").exists() and not (tmp_path / "z.mcap").exists()


def test_run_takes_a_path_a_toml_text_or_a_dict():
    path = ROOT / "assets" / "maneuvers" / "zigzag-10-10.toml"
    expected = cli_json("run", str(path))
    assert dorsal.run(path).metrics == expected
    assert dorsal.run(path.read_text()).metrics == expected
    maneuver = {
        "name": "held rudder",
        "dof": 3,
        "duration_s": 30.0,
        "sample_rate_hz": 5.0,
        "step": [{"when": {"time_s": 0.0}, "rudder_deg": 10.0}],
    }
    run = dorsal.run(maneuver)
    assert run.t[-1] == 30.0 and run.table["rudder_deg"][-1] == pytest.approx(10.0)


def test_stability_has_complex_eigenvalues_and_the_clis_numbers():
    s = dorsal.stability(dorsal_x=0.15)
    c = cli_json("stability", "--dorsal-x", "0.15")
    eig = s["horizontal"]["eigenvalues"]
    assert eig.dtype == complex
    np.testing.assert_array_equal(eig, [complex(re, im) for re, im in c["horizontal"]["eigenvalues"]])
    assert s["horizontal"]["criterion"] == c["horizontal"]["criterion"]
    points = dorsal.stability(dorsal_x=[0.0, 0.15])
    assert isinstance(points, list) and len(points) == 2


def test_coeffs_sensitivity_uncertainty_and_the_vehicle_class():
    assert dorsal.coeffs(dorsal_x=0.15) == cli_json("coeffs", "--dorsal-x", "0.15")
    v = dorsal.Vehicle("remus100-trakht2019").with_fin(x=0.15, angle=-10)
    assert v.coefficients() == cli_json("coeffs", "--dorsal-x", "0.15", "--dorsal-angle", "-10")
    assert dorsal.turn(10, vehicle=v).metrics == cli_json("turn", "--rudder", "10", "--dorsal-x", "0.15", "--dorsal-angle", "-10")
    # A stronger Munk moment (more negative: more destabilising to starboard) turns the vehicle faster.
    munk = dorsal.Vehicle().with_coefficients(Nuv_munk=-40.0)
    assert munk.coefficients()["Nuv_munk"] == -40.0
    faster = dorsal.turn(10, vehicle=munk).metrics["yaw_rate_deg_s"]
    assert faster > 1.01 * dorsal.turn(10).metrics["yaw_rate_deg_s"], faster
    with pytest.raises(dorsal.DorsalError, match="Nrr"):
        dorsal.turn(10, vehicle=dorsal.Vehicle().with_coefficients(Nrr=-20.0))
    assert dorsal.sensitivity(maneuver="stability") == cli_json("sensitivity", "--maneuver", "stability")
    assert dorsal.uncertainty(20, seed=3) == cli_json("uncertainty", "--samples", "20", "--seed", "3")


def test_a_sweep_is_the_clis_csv_and_its_shards_add_up_to_it():
    table = dorsal.sweep(rudder="5:15:5", dorsal_x=[0.0, 0.15], sample_rate=2)
    text = cli("sweep", "--rudder", "5:15:5", "--dorsal-x", "0,0.15", "--sample-rate", "2")
    rows = list(csv.reader(io.StringIO(text)))
    assert list(table) == rows[0] and table.rows == 6
    # At full precision: the CLI's cells are the table's numbers written with their decimals.
    column = rows[0].index("yaw_rate_deg_s")
    assert [f"{v:.6f}" for v in table["yaw_rate_deg_s"]] == [r[column] for r in rows[1:]]
    assert any(f"{v:.6f}" != repr(v) for v in table["yaw_rate_deg_s"])
    for name in ("rudder_deg", "dorsal_x_m"):
        assert [float(r[rows[0].index(name)]) for r in rows[1:]] == list(table[name]), name
    assert table["dorsal_deployed"].dtype == bool
    points = dorsal.sweep_points(rudder="5:15:5", dorsal_x=[0.0, 0.15], sample_rate=2)
    assert len(points) == 6
    shards = [dorsal.run_points(points[:4]), dorsal.run_points(pickle.loads(pickle.dumps(points[4:])))]
    joined = dorsal.Table.concat(shards)
    for name in table:
        np.testing.assert_array_equal(joined[name], table[name], err_msg=name)
    pd = pytest.importorskip("pandas")
    assert isinstance(table.to_pandas(), pd.DataFrame)


@pytest.mark.parametrize(
    "call, keyword",
    [
        (lambda: dorsal.turn(rudder=45), "rudder 45"),
        (lambda: dorsal.turn(rudder="abc"), "rudder"),
        (lambda: dorsal.turn(rudder=10, vehicle="remus-9000"), "vehicle"),
        (lambda: dorsal.turn(rudder=10, dorsal_x=3.0), "dorsal_x"),
        (lambda: dorsal.turn(rudder=10, current=(9, 0)), "current"),
        (lambda: dorsal.turn(rudder=10, waves="height=1,period=0"), "waves"),
        (lambda: dorsal.turn(rudder=10, waves=(1, 6)), "waves"),
        (lambda: dorsal.sweep(rudder=10, waves="swell=2"), "waves"),
        (lambda: dorsal.zigzag(rudder=10, switches=[1, 2]), "switches"),
        (lambda: dorsal.depth_change(5, from_=-1), "from"),
        (lambda: dorsal.run({"name": "x", "dof": 3, "duration_s": -1.0}), "duration_s"),
        (lambda: dorsal.run({"name": "x", "dof": 3, "duration_s": 10.0, "warp": 1}), "warp"),
        (lambda: dorsal.run(42), "maneuver"),
        (lambda: dorsal.sweep(rudder=10, fin_x=0.1), "fin_x"),
        (lambda: dorsal.sweep(rudder=10, spacing=30), "spacing"),
        (lambda: dorsal.turn(10, fin_x=0.1), "fin_x"),
        (lambda: dorsal.zigzag(dof="six"), "dof"),
        (lambda: dorsal.Vehicle("remus-9000"), "remus-9000"),
        (lambda: dorsal.turn(10, vehicle=dorsal.Vehicle().with_coefficients(Nxx=1.0)), "Nxx"),
    ],
)
def test_bad_arguments_raise_a_dorsal_error_naming_them(call, keyword):
    with pytest.raises(dorsal.DorsalError) as e:
        call()
    assert isinstance(e.value, ValueError)
    message = str(e.value)
    assert keyword in message, message
    assert "--" not in message and "/tmp/dorsal-" not in message, message


def test_runs_release_the_gil():
    # While a long run goes on in a thread, this thread keeps running Python: the GIL is released.
    done = threading.Event()
    thread = threading.Thread(target=lambda: (dorsal.turn(10, duration=1500, sample_rate=1), done.set()))
    ticks = 0
    thread.start()
    while not done.is_set():
        ticks += 1
    thread.join()
    assert ticks > 10_000, ticks


def test_results_pickle():
    run = dorsal.turn(10, dorsal_x=0.15, duration=20, sample_rate=5)
    back = pickle.loads(pickle.dumps(run))
    assert back.metrics == run.metrics and back.events == run.events and back.ended_by == run.ended_by
    for name in run.table:
        np.testing.assert_array_equal(back.table[name], run.table[name])
    v = dorsal.Vehicle().with_fin(x=0.1).with_coefficients(Yvv=-140.0)
    assert pickle.loads(pickle.dumps(v)) == v


@pytest.mark.parametrize(
    "call, keyword, field",
    [
        (lambda: dorsal.Vehicle(3), "vehicle", "vehicle"),
        (lambda: dorsal.Vehicle().with_fin(x="x"), "x", "x"),
        (lambda: dorsal.Vehicle().with_ventral(area=True), "area", "area"),
        (lambda: dorsal.spiral(hold=1e-300), "hold", "hold"),
        (lambda: dorsal.sensitivity(rudder=1e-300), "rudder", "rudder"),
        # A conflict: the survey's `fin` (never, the default) against the planform keyword given, both named.
        (lambda: dorsal.survey(dorsal_sweep=10.0), "dorsal_sweep", "fin"),
        (lambda: dorsal.pullout(after=1e300), "after", "turn_duration + after"),
    ],
)
def test_the_python_campaigns_findings_name_the_keyword_as_written(call, keyword, field):
    """Issue 32's Python mutation campaign (.ci/mutation-campaign-python.py): each was a TypeError, a field of
    another name, or a message without the keyword."""
    with pytest.raises(dorsal.ParameterError) as raised:
        call()
    message = str(raised.value)
    assert re.search(rf"(?<![a-z_]){keyword}(?![a-z_])", message), message
    assert raised.value.field == field, (raised.value.field, message)
