//! The thesis's qualitative results (validation-public §3), as tests on the `remus100-trakht2019-published` preset
//! that reproduces its figures (§4 there says why), and what physics says of the default model.

use dorsal::maneuvers::turn::TurnSpec;
use dorsal::model::forces::groups::grouped;
use dorsal::model::vehicle::Vehicle;
use dorsal::report::studies::{run_studies, StudyGrid};
use dorsal::studies::sweep::{run_sweep, SweepAxes, SweepRow};

const PUBLISHED: &str = "remus100-trakht2019-published";

fn rudders() -> Vec<f64> {
    (1..=10).map(f64::from).collect()
}

fn sweep(preset: &str, axes: SweepAxes) -> Vec<SweepRow> {
    let base = Vehicle::preset(preset).unwrap();
    run_sweep(
        &base,
        &axes.points(),
        &TurnSpec {
            sample_interval_s: 0.05,
            ..Default::default()
        },
        &|_, _, _| {},
    )
    .unwrap()
}

fn bare(preset: &str) -> Vec<SweepRow> {
    sweep(
        preset,
        SweepAxes {
            rudder_deg: rudders(),
            ..Default::default()
        },
    )
}

fn with_fin(preset: &str, x: f64, angle: f64) -> Vec<SweepRow> {
    sweep(
        preset,
        SweepAxes {
            rudder_deg: rudders(),
            dorsal_x_m: Some(vec![x]),
            dorsal_angle_deg: Some(vec![angle]),
            ..Default::default()
        },
    )
}

fn group(row: &SweepRow, name: &str, axis: usize) -> f64 {
    grouped(&row.steady_forces).into_iter().find(|g| g.0 == name).unwrap().1[axis]
}

#[test]
fn trends_over_rudder_angle_are_monotone() {
    let rows = bare(PUBLISHED);
    for pair in rows.windows(2) {
        let (a, b) = (&pair[0].metrics, &pair[1].metrics);
        assert!(b.radius_m.unwrap() < a.radius_m.unwrap(), "radius falls");
        assert!(b.surge_m_s < a.surge_m_s, "surge falls");
        assert!(b.yaw_rate_deg_s > a.yaw_rate_deg_s, "yaw rate grows");
        assert!(b.drift_deg > a.drift_deg, "drift grows");
    }
    // The thesis's Fig. 14: the 10° run's surge falls to about 1.2 m/s; the yaw rate settles within 10–15 s.
    let last = rows.last().unwrap().metrics;
    assert!((last.surge_m_s - 1.2).abs() < 0.05, "{}", last.surge_m_s);
    assert!(rows.iter().all(|r| r.metrics.settle_time_s.unwrap() < 15.0));
}

#[test]
fn a_fin_at_the_cg_gains_nothing_and_a_forward_fin_gains() {
    let bare = bare(PUBLISHED);
    let at_cg = with_fin(PUBLISHED, 0.0, 0.0);
    let forward = with_fin(PUBLISHED, 0.4, 0.0);
    for ((b, c), f) in bare.iter().zip(&at_cg).zip(&forward) {
        // "Improves neither radius nor yaw rate": at small rudder the fin at the CG even damps the turn.
        let gain = c.metrics.yaw_rate_deg_s / b.metrics.yaw_rate_deg_s - 1.0;
        assert!(
            gain < 0.005,
            "rudder {}: fin at the CG gains {gain}",
            b.point.rudder_deg
        );
        assert!(
            c.metrics.radius_m.unwrap() >= 0.99 * b.metrics.radius_m.unwrap(),
            "no radius gain at the CG"
        );
        assert!(
            f.metrics.yaw_rate_deg_s > b.metrics.yaw_rate_deg_s,
            "rudder {}: forward fin turns faster",
            b.point.rudder_deg
        );
        assert!(
            f.metrics.radius_m.unwrap() < b.metrics.radius_m.unwrap(),
            "forward fin turns tighter"
        );
        // With a fin the drift angle is smaller, and it grows as the fin moves forward.
        assert!(
            c.metrics.drift_deg < b.metrics.drift_deg,
            "rudder {}: drift with the fin",
            b.point.rudder_deg
        );
        assert!(
            f.metrics.drift_deg > c.metrics.drift_deg,
            "rudder {}: drift grows forward",
            b.point.rudder_deg
        );
    }
}

#[test]
fn moving_the_fin_forward_shifts_the_force_balance_as_the_thesis_says() {
    // At rudder 4° (at 10° the yaw rate peaks near x = 0.3 m and falls 0.5 % by 0.4 m).
    let xs = [0.0, 0.1, 0.2, 0.3, 0.4];
    let rows: Vec<SweepRow> = xs.iter().map(|&x| with_fin(PUBLISHED, x, 0.0).swap_remove(3)).collect();
    assert_eq!(rows[0].point.rudder_deg, 4.0);
    for pair in rows.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        assert!(
            b.metrics.yaw_rate_deg_s > a.metrics.yaw_rate_deg_s,
            "yaw rate grows as the fin moves forward"
        );
        assert!(
            b.metrics.drift_deg > a.metrics.drift_deg,
            "drift grows as the fin moves forward"
        );
        assert!(
            group(b, "hydrodynamic", 1) > group(a, "hydrodynamic", 1),
            "hydrodynamic force grows"
        );
        assert!(group(b, "rudder", 1) > group(a, "rudder", 1), "rudder lift grows");
        assert!(group(b, "dorsal_fin", 1) < group(a, "dorsal_fin", 1), "fin lift falls");
        assert!(group(b, "drag", 1) > group(a, "drag", 1), "Y drag grows");
    }
}

#[test]
fn the_counter_rotated_fin_raises_the_turning_rate_substantially() {
    let bare = bare(PUBLISHED);
    let counter = with_fin(PUBLISHED, 0.15, -10.0);
    let (b, c) = (bare.last().unwrap(), counter.last().unwrap());
    let gain = c.metrics.yaw_rate_deg_s / b.metrics.yaw_rate_deg_s - 1.0;
    assert!(gain > 0.05, "rudder +10°, fin −10° at 0.15 m: gain {gain}");
    // Turned with the rudder instead, the same fin costs yaw rate.
    let along = with_fin(PUBLISHED, 0.15, 10.0);
    assert!(along.last().unwrap().metrics.yaw_rate_deg_s < b.metrics.yaw_rate_deg_s);
}

#[test]
fn steady_force_balance_has_the_thesis_signs() {
    for row in bare(PUBLISHED) {
        let r = row.point.rudder_deg;
        assert!(group(&row, "gyroscopic", 1) < 0.0, "{r}°: gyroscopic Y < 0");
        for g in ["rudder", "drag", "hydrodynamic"] {
            assert!(group(&row, g, 1) > 0.0, "{r}°: {g} Y > 0");
        }
        assert!(
            group(&row, "rudder", 5) < 0.0 && group(&row, "drag", 5) < 0.0,
            "{r}°: rudder and drag N < 0"
        );
        assert!(
            group(&row, "hydrodynamic", 5) > 0.0,
            "{r}°: the hydrodynamic moment balances them"
        );
    }
}

#[test]
fn the_report_computes_and_reports_the_counter_rotated_gain_for_both_models() {
    let grid = StudyGrid::quick();
    for preset in ["remus100-trakht2019", PUBLISHED] {
        let studies = run_studies(preset, &grid).unwrap();
        let best = *studies.best_per_rudder().last().unwrap();
        assert!(
            best.fin_angle_deg < 0.0,
            "{preset}: the best fin at rudder +10° is counter-rotated"
        );
        assert!(
            best.yaw_rate_gain_pct() > 5.0 && best.radius_change_pct() < 0.0,
            "{preset}: {best:?}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let all = dorsal::report::write_report(dir.path(), &grid).unwrap();
    let text = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(text.contains("## Headline") && text.contains("Why the two models differ"));
    let best = all[1].best_per_rudder().last().copied().unwrap();
    assert!(
        text.contains(&format!("{:+.1} %", best.yaw_rate_gain_pct())),
        "the headline gain is in the report"
    );
    for png in [
        "circles.png",
        "force_balance.png",
        "fin_angle_maps_remus100-trakht2019-published.png",
    ] {
        let bytes = std::fs::read(dir.path().join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{png}");
    }
}

#[test]
fn the_physical_default_turns_harder_and_a_fixed_forward_fin_slightly_hinders_it() {
    // equations note §5.2: with the physical sign the same model turns harder, and a fixed forward fin slightly
    // reduces the yaw rate.
    let default = "remus100-trakht2019";
    let (physical, published) = (bare(default), bare(PUBLISHED));
    for (a, b) in physical.iter().zip(&published) {
        assert!(a.metrics.yaw_rate_deg_s > b.metrics.yaw_rate_deg_s);
    }
    let forward = with_fin(default, 0.4, 0.0);
    assert!(forward.last().unwrap().metrics.yaw_rate_deg_s < physical.last().unwrap().metrics.yaw_rate_deg_s);
}
