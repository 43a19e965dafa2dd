"""The package on the library's typed front door: a held Simulator equals the module functions and the CLI, the
keywords are the catalogue's, errors are typed with the field they blame, and a long loop holds its memory."""

from __future__ import annotations

import inspect
import pickle
from pathlib import Path

import numpy as np
import pytest

import dorsal
from dorsal import _dorsal

from test_api import cli_json

ROOT = Path(__file__).resolve().parents[2]


def test_a_held_simulator_gives_the_module_functions_and_the_clis_results():
    sim = dorsal.Simulator(dorsal_x=0.15, dorsal_angle=-10)
    expected = cli_json("turn", "--rudder", "10", "--dorsal-x", "0.15", "--dorsal-angle", "-10")
    assert sim.turn(10).metrics == expected
    assert dorsal.turn(10, dorsal_x=0.15, dorsal_angle=-10).metrics == expected
    # The same simulator runs any maneuver, its models derived once.
    assert sim.zigzag(20, 20).metrics == cli_json(
        "zigzag", "--rudder", "20", "--switch", "20", "--dorsal-x", "0.15", "--dorsal-angle", "-10"
    )
    assert sim.maneuver("depth-change", to=12, duration=30).metrics == cli_json(
        "depth-change", "--to", "12", "--duration", "30", "--dorsal-x", "0.15", "--dorsal-angle", "-10"
    )
    assert sim.coeffs() == cli_json("coeffs", "--dorsal-x", "0.15", "--dorsal-angle", "-10")
    s = sim.stability()
    c = cli_json("stability", "--dorsal-x", "0.15", "--dorsal-angle", "-10")
    assert s["horizontal"]["criterion"] == c["horizontal"]["criterion"]
    assert s["derivatives"] == c["derivatives"]


def test_the_python_functions_are_the_catalogues():
    # One function and one simulator method per maneuver of the library's catalogue, with its keywords in order,
    # the leading ones positional, and a docstring from its parameters' meanings: none is written in Python.
    catalogue = _dorsal.maneuvers()
    assert [e["key"] for e in catalogue] == ["turn", "zigzag", "pullout", "spiral", "depth-change", "survey"]
    for entry in catalogue:
        name = entry["key"].replace("-", "_")
        function = getattr(dorsal, name)
        assert name in dorsal.__all__
        params = inspect.signature(function).parameters
        own = [p for p, v in params.items() if v.kind != v.VAR_KEYWORD]
        assert own == [p["keyword"] for p in entry["parameters"]], name
        positional = [p for p, v in params.items() if v.kind == v.POSITIONAL_OR_KEYWORD]
        assert positional == [p["keyword"] for p in entry["parameters"] if p["positional"]], name
        method = getattr(dorsal.Simulator, name)
        assert list(inspect.signature(method).parameters)[1:-1] == own, name
        for p in entry["parameters"]:
            assert f"``{p['keyword']}``" in function.__doc__, (name, p["keyword"])
    assert inspect.signature(dorsal.turn).parameters["rudder"].default is inspect.Parameter.empty
    assert "default 65.0" in dorsal.turn.__doc__
    assert dorsal.zigzag(12, 8).metrics == dorsal.zigzag(rudder=12, switch=8).metrics
    with pytest.raises(TypeError):
        dorsal.survey(4)  # the survey's keywords are keyword-only


@pytest.mark.parametrize(
    "call, kind, field",
    [
        (lambda: dorsal.turn(rudder=99), dorsal.ParameterError, "rudder"),
        (lambda: dorsal.turn(rudder="abc"), dorsal.ParameterError, "rudder"),
        (lambda: dorsal.zigzag(switches=2.5), dorsal.ParameterError, "switches"),
        (lambda: dorsal.turn(10, fin_x=0.1), dorsal.ParameterError, "fin_x"),
        (lambda: dorsal.turn(10, dorsal_x=3.0), dorsal.ParameterError, "dorsal_x"),
        (lambda: dorsal.depth_change(5, from_=-1), dorsal.ParameterError, "from_"),
        (lambda: dorsal.turn(10, sample_rate=5000), dorsal.ParameterError, "sample_rate"),
        (lambda: dorsal.turn(10, duration=7000, sample_rate=1000), dorsal.ParameterError, "duration"),
        (lambda: dorsal.stability(speed=0.01), dorsal.ParameterError, "speed"),
        (lambda: dorsal.Simulator().sensitivity(step=50), dorsal.ParameterError, "step"),
        (lambda: dorsal.Vehicle("remus-9000"), dorsal.VehicleError, "vehicle"),
        (lambda: dorsal.Simulator(dorsal.Vehicle().with_coefficients(Nxx=1.0)), dorsal.VehicleError, "coefficients.Nxx"),
        (lambda: dorsal.run({"name": "x", "dof": 3, "duration_s": -1.0}), dorsal.ManeuverError, "duration_s"),
    ],
)
def test_errors_are_typed_and_name_the_field(call, kind, field):
    with pytest.raises(kind) as e:
        call()
    assert isinstance(e.value, dorsal.DorsalError) and isinstance(e.value, ValueError)
    assert e.value.field == field, (e.value.field, str(e.value))
    assert "--" not in str(e.value), str(e.value)
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is kind and back.field == field and str(back) == str(e.value)


def test_a_bad_vehicle_file_field_is_named(tmp_path):
    text = dorsal.Vehicle().to_toml()
    bad = tmp_path / "bad.toml"
    line = next(l for l in text.splitlines() if l.startswith("diameter_m"))
    bad.write_text(text.replace(line, "diameter_m = -1.0"))
    with pytest.raises(dorsal.VehicleError) as e:
        dorsal.Vehicle(bad)
    assert e.value.field == "hull.diameter_m", (e.value.field, str(e.value))


def test_a_runs_table_is_the_runs_samples_and_saves_without_simulating_again(tmp_path):
    run = dorsal.Simulator().turn(10, duration=10, sample_rate=10)
    table = run.table
    # The columns are the run's numbers, not the CSV's rounding of them: the speed agrees with its components to
    # the last bit.
    u, v, w = table["u_m_s"], table["v_m_s"], table["w_m_s"]
    np.testing.assert_array_equal(table["speed_m_s"], np.sqrt(u * u + v * v + w * w))
    assert table["time_s"][-1] == 10.0 and len(table["time_s"]) == 101
    run.save_csv(tmp_path / "a.csv")
    run.save_csv(tmp_path / "b.csv")
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    with pytest.raises(dorsal.DorsalError, match="unpickled"):
        pickle.loads(pickle.dumps(run)).save_csv(tmp_path / "c.csv")


def _rss_kib() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4


def test_a_long_loop_holds_its_memory_flat():
    sim = dorsal.Simulator()
    for _ in range(1_000):
        sim.turn(10, duration=1, sample_rate=1)
        dorsal.turn(10, duration=1, sample_rate=1)
    before = _rss_kib()
    for _ in range(5_000):
        sim.turn(10, duration=1, sample_rate=1)
        dorsal.turn(10, duration=1, sample_rate=1)
    grown = _rss_kib() - before
    assert grown < 8 * 1024, f"{grown} KiB more after 10,000 calls"


def test_an_edited_vehicle_file_is_read_again(tmp_path):
    path = tmp_path / "v.toml"
    text = dorsal.Vehicle().to_toml()
    path.write_text(text)
    before = dorsal.turn(10, vehicle=str(path), duration=10).metrics["radius_m"]
    line = next(l for l in text.split("[rudder]")[1].splitlines() if l.startswith("area_m2"))
    area = float(line.split("=")[1])
    path.write_text(text.replace(line, f"area_m2 = {area * 1.5!r}", 1))
    after = dorsal.turn(10, vehicle=str(path), duration=10).metrics["radius_m"]
    assert after != before
    assert after == cli_json("turn", "--rudder", "10", "--duration", "10", "--vehicle", str(path))["radius_m"]


def test_a_depth_change_starts_at_from_and_refuses_what_the_cli_refuses():
    assert dorsal.depth_change(10, depth=5, from_=3, duration=20).metrics == cli_json(
        "depth-change", "--to", "10", "--depth", "5", "--from", "3", "--duration", "20"
    )
    for call, field in [(lambda: dorsal.depth_change(10, dof=3), "dof"), (lambda: dorsal.depth_change(10, no_autopilot=True), "no_autopilot")]:
        with pytest.raises(dorsal.ParameterError) as e:
            call()
        assert e.value.field == field


def test_a_survey_takes_the_fin_of_its_vehicle_as_the_cli_does():
    with pytest.raises(dorsal.ParameterError) as e:
        dorsal.survey(vehicle=dorsal.Vehicle().with_fin(x=0.1), lanes=2, length=40)
    assert e.value.field == "fin"
    with pytest.raises(dorsal.ParameterError):
        dorsal.Simulator(no_dorsal=True).survey(fin="always", lanes=2, length=40)
    assert dorsal.Simulator(dorsal_x=0.1).survey(fin="always", lanes=2, length=40, sample_rate=2).metrics == cli_json(
        "survey", "--fin", "always", "--dorsal-x", "0.1", "--lanes", "2", "--length", "40", "--sample-rate", "2"
    )


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: dorsal.uncertainty(2.0), "samples"),
        (lambda: dorsal.uncertainty(2, seed=-1), "seed"),
        (lambda: dorsal.sensitivity(rudder="10"), "rudder"),
        (lambda: dorsal.sensitivity(maneuver=5), "maneuver"),
        (lambda: dorsal.stability(speed=object()), "speed"),
    ],
)
def test_a_study_keyword_of_the_wrong_type_is_a_parameter_error(call, field):
    with pytest.raises(dorsal.ParameterError) as e:
        call()
    assert e.value.field == field
