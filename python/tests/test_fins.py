"""The fins' planform and the dorsal + ventral pair through Python: the same names as the CLI's flags, the same
numbers as its JSON, bad fins refused naming the keyword."""

import math
import pytest

import dorsal
from test_api import cli_json


def eq61(span, area):
    return 1.0 / (1.0 / (2.0 * math.pi * 0.9) + 1.0 / (math.pi * 2.0 * span * span / area))


def test_coeffs_lists_every_fin_with_the_lift_slope_of_its_planform():
    c = dorsal.coeffs(dorsal_x=0.15, dorsal_span=0.13, dorsal_area=0.0071, ventral_area=0.004)
    names = [f["name"] for f in c["fins"]]
    assert names == ["dorsal_fin", "ventral_fin"]
    assert abs(c["fins"][0]["lift_slope"] - eq61(0.13, 0.0071)) < 1e-12
    assert c["fins"][1]["z_cp_m"] > 0 > c["fins"][0]["z_cp_m"]
    assert c == cli_json(*["coeffs", "--dorsal-x", "0.15", "--dorsal-span", "0.13", "--dorsal-area", "0.0071", "--ventral-area", "0.004"])


def test_the_linked_pair_turns_as_the_cli_and_cancels_its_roll():
    run = dorsal.turn(15, dof=6, dorsal_x=0.15, ventral_linked=True)
    assert run.metrics == cli_json(*["turn", "--rudder", "15", "--dof", "6", "--dorsal-x", "0.15", "--ventral-linked"])
    k_dorsal, k_ventral = run.table["dorsal_fin_K_nm"], run.table["ventral_fin_K_nm"]
    erected = run.table["fin_fraction"] >= 1.0
    assert erected.sum() > 1000
    assert (abs(k_dorsal + k_ventral)[erected] <= 0.01 * abs(k_dorsal)[erected] + 1e-12).all()
    vehicle = dorsal.Vehicle().with_fin(x=0.15).with_ventral(linked=True)
    same = dorsal.turn(15, dof=6, vehicle=vehicle)
    assert same.metrics["roll_deg"] == run.metrics["roll_deg"]
    assert "ventral_fin_Y_n" not in dorsal.turn(15, dorsal_x=0.15).table


def test_a_swept_tapered_fin_matches_the_cli():
    vehicle = dorsal.Vehicle().with_fin(x=0.1, span=0.12, root_chord=0.08, tip_chord=0.03, sweep=30)
    mine = dorsal.Simulator(vehicle).coeffs()["fins"][0]
    theirs = cli_json(*["coeffs", "--dorsal-x", "0.1", "--dorsal-span", "0.12", "--dorsal-root-chord", "0.08",
         "--dorsal-tip-chord", "0.03", "--dorsal-sweep", "30"])["fins"][0]
    assert mine == theirs
    assert abs(mine["area_m2"] - 0.12 * (0.08 + 0.03) / 2) < 1e-15


@pytest.mark.parametrize(
    "keywords, field",
    [
        (dict(dorsal_tip_chord=0.09), "dorsal_tip_chord"),
        (dict(dorsal_sweep=90.0), "dorsal_sweep"),
        (dict(dorsal_span=1.5), "dorsal_span"),
        (dict(ventral_x=5.0), "ventral_x"),
        (dict(ventral_span="tall"), "ventral_span"),
        (dict(no_ventral=True, ventral_x=0.1), "no_ventral"),
        (dict(ventral_linked=True, ventral_angle=3.0), "ventral_linked"),
        (dict(dorsal_spam=0.1), "dorsal_spam"),
    ],
)
def test_bad_fins_name_the_keyword(keywords, field):
    with pytest.raises(dorsal.ParameterError) as e:
        dorsal.coeffs(**keywords)
    assert e.value.field == field, str(e.value)


def test_design_is_the_clis_and_names_bad_keywords():
    mine = dorsal.design(
        "turn",
        rudder=15,
        minimize="radius_m",
        vary={"dorsal_x": (0.0, 0.4), "dorsal_angle": (-20.0, 20.0)},
        constraints=["drag_increase_pct<=3"],
        budget=60,
        sample_rate=10,
    )
    theirs = cli_json(
        "design", "--rudder", "15", "--minimize", "radius_m", "--vary", "dorsal-x=0:0.4,dorsal-angle=-20:20",
        "--constraint", "drag_increase_pct<=3", "--budget", "60",
    )
    history = mine.pop("history")
    assert mine == theirs
    assert len(history) == mine["runs"] <= 60
    assert mine["best"]["metrics"]["drag_increase_pct"] <= 3
    assert mine["best"]["metrics"]["radius_m"] == min(
        p["metrics"]["radius_m"] for p in history if p["feasible"]
    )
    for kwargs, field in [
        (dict(vary={"dorsal_height": (0, 1)}, minimize="radius_m"), "vary"),
        (dict(vary={"dorsal_x": (0, 0.4)}, minimize="radius"), "metric"),
        (dict(vary={"dorsal_x": (0, 0.4)}), "minimize"),
        (dict(vary={"dorsal_x": (0, 0.4)}, minimize="radius_m", budget=3), "budget"),
        (dict(vary={"dorsal_x": (0, 0.4)}, minimize="radius_m", pareto="less:drag"), "pareto"),
    ]:
        with pytest.raises(dorsal.ParameterError) as e:
            dorsal.design("turn", rudder=15, **kwargs)
        assert e.value.field == field, str(e.value)


def test_a_sweep_takes_the_planform_keywords_as_axes_as_the_cli():
    table = dorsal.sweep(15, dorsal_x=0.15, dorsal_span=[0.06, 0.14], dorsal_sweep="0:40:40", ventral_linked=True)
    assert list(table["dorsal_span_m"]) == [0.06, 0.14, 0.06, 0.14]
    assert list(table["dorsal_sweep_deg"]) == [0.0, 0.0, 40.0, 40.0]
    for i in range(4):
        run = dorsal.turn(15, dorsal_x=0.15, dorsal_span=float(table["dorsal_span_m"][i]),
                          dorsal_sweep=float(table["dorsal_sweep_deg"][i]), ventral_linked=True)
        assert abs(table["radius_m"][i] - run.metrics["radius_m"]) < 1e-12
    with pytest.raises(dorsal.ParameterError) as e:
        dorsal.sweep(15, ventral_area=[0.004, 0.005], no_ventral=True)
    assert e.value.field == "no_ventral", str(e.value)
    for bad in (dict(dorsal_sweep=[0, 95]), dict(dorsal_span=[0.0, 0.1]), dict(dorsal_tip_chord="-1:1:1")):
        with pytest.raises(dorsal.ParameterError) as e:
            dorsal.sweep(15, **bad)
        assert e.value.field == next(iter(bad)), str(e.value)


def test_a_vehicle_file_with_a_fin_list_is_the_pair(tmp_path):
    preset = dorsal.Vehicle().to_toml()
    start = preset.index("[dorsal_fin]")
    end = preset.index("\n[", start + 1)
    fin = ("deployed = true\narea_m2 = 0.0062\nx_m = 0.15\nangle_deg = 0.0\nspan_m = 0.0943\nlift_slope_a0 = 0.9\n"
           "crossflow_cd = 0.56\ncd0 = 0.02\n")
    listed = (preset[:start] + '[[fin]]\nname = "dorsal"\nmount = "above"\n' + fin
              + '\n[[fin]]\nname = "anal"\nmount = "below"\nlinked_to = "dorsal"\n' + fin + preset[end:])
    path = tmp_path / "pair.toml"
    path.write_text(listed)
    mine = dorsal.turn(15, dof=6, vehicle=dorsal.Vehicle(path))
    theirs = dorsal.turn(15, dof=6, vehicle=dorsal.Vehicle().with_fin(x=0.15).with_ventral(linked=True))
    assert mine.metrics["roll_deg"] == theirs.metrics["roll_deg"]
    path.write_text(listed.replace('linked_to = "dorsal"', 'linked_to = "caudal"'))
    with pytest.raises(dorsal.VehicleError) as e:
        dorsal.Vehicle(path)
    assert "fin[1].linked_to" in str(e.value)


@pytest.mark.parametrize(
    "make, keyword",
    [
        (lambda: dorsal.Vehicle().with_fin(x=float("inf")), "x"),
        (lambda: dorsal.Vehicle().with_fin(x=0.1, area=5.0), "area"),
        (lambda: dorsal.Vehicle().with_fin(x=0.1, span=-0.1), "span"),
        (lambda: dorsal.Vehicle().with_ventral(sweep=89.0), "sweep"),
    ],
)
def test_a_bad_fin_is_refused_by_with_fin_naming_its_keyword(make, keyword):
    """Refused when the fin is made, not at its first run, naming the method's keyword (``x``, not ``dorsal_x``)."""
    with pytest.raises(dorsal.ParameterError) as raised:
        make()
    assert raised.value.field == keyword and str(raised.value).startswith(keyword + " "), str(raised.value)
