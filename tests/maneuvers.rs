//! The maneuver engine against independent expectations: the turn through the engine reproduces the turn of the
//! code before the engine (fixture recorded from it), events land exactly on their thresholds whatever the sample
//! rate, mirror symmetry, the pull-out's decay, autopilots holding depth, actuator rate limits as computed by hand,
//! and a fin deployed mid-turn.

use dorsal::engine::program::RudderCommand;
use dorsal::maneuvers::turn::{run_turn, TurnSpec};
use dorsal::model::motion::Model;
use dorsal::model::vehicle::{DorsalOverride, Vehicle};
use dorsal::Simulator;

fn fin(x: f64, angle: f64) -> DorsalOverride {
    DorsalOverride {
        x_m: Some(x),
        area_m2: None,
        angle_deg: Some(angle),
        ..Default::default()
    }
}

#[test]
fn the_turn_through_the_engine_reproduces_the_recorded_3dof_history_to_1e_9() {
    let text = include_str!("data/turn_history_3dof.csv");
    let base = Vehicle::default_remus();
    let cases = [
        ("bare_10", base.clone(), 10.0),
        ("fin_10", fin(0.15, -10.0).apply(&base).unwrap(), 10.0),
        (
            "published_m20",
            Vehicle::preset("remus100-trakht2019-published").unwrap(),
            -20.0,
        ),
    ];
    let mut checked = 0;
    for (case, vehicle, rudder) in cases {
        let turn = run_turn(
            &Simulator::new(vehicle.clone()).expect("the vehicle is valid"),
            &TurnSpec {
                rudder_deg: rudder,
                ..Default::default()
            },
        )
        .unwrap();
        for line in text.lines().filter(|l| l.starts_with(&format!("{case},"))) {
            let fields: Vec<f64> = line.split(',').skip(1).map(|v| v.parse().unwrap()).collect();
            let index = (fields[0] / 0.02).round() as usize;
            let sample = &turn.samples()[index];
            assert!((sample.time_s - fields[0]).abs() < 1e-12);
            let y = sample.state.to_array3();
            for k in 0..6 {
                assert!(
                    (y[k] - fields[k + 1]).abs() <= 1e-9 * (1.0 + fields[k + 1].abs()),
                    "{case} t = {} state {k}: {} vs recorded {}",
                    fields[0],
                    y[k],
                    fields[k + 1]
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 393);
}

use dorsal::analysis::stability::HorizontalStability;
use dorsal::engine::program::{FinCommand, Maneuver, Step, Trigger};
use dorsal::engine::{EndedBy, RunResult};
use dorsal::maneuvers::depth_change::{DepthChangeMetrics, DepthChangeSpec};
use dorsal::maneuvers::pullout::{PulloutMetrics, PulloutSpec};
use dorsal::maneuvers::turn_metrics::TurnMetrics;
use dorsal::maneuvers::zigzag::{nomoto_fit, ZigzagMetrics, ZigzagSpec};
use dorsal::model::motion::Dof;

fn run(vehicle: &Vehicle, maneuver: &Maneuver) -> RunResult {
    Simulator::new(vehicle.clone())
        .unwrap()
        .run(maneuver)
        .unwrap()
        .into_result()
}

fn zigzag(vehicle: &Vehicle, spec: &ZigzagSpec) -> (RunResult, ZigzagMetrics) {
    let r = run(vehicle, &spec.maneuver(Default::default()));
    let m = ZigzagMetrics::from_run(&r, spec);
    (r, m)
}

#[test]
fn zigzag_switches_land_on_the_switching_heading_whatever_the_sample_rate() {
    let vehicle = Vehicle::default_remus();
    let mut reference: Option<ZigzagMetrics> = None;
    for rate in [50.0, 1.0, 0.1] {
        let spec = ZigzagSpec {
            sample_rate_hz: rate,
            ..Default::default()
        };
        let (r, m) = zigzag(&vehicle, &spec);
        assert_eq!(m.switch_times_s.len(), 4);
        for (k, e) in r.events.iter().filter(|e| (1..=4).contains(&e.step)).enumerate() {
            let expected = if k % 2 == 0 { 10.0 } else { -10.0 };
            let heading = (e.state.attitude_rad.z - r.initial_heading_rad).to_degrees();
            assert!(
                (heading - expected).abs() < 1e-6,
                "rate {rate} switch {k}: heading {heading}"
            );
        }
        // The switch's command acts from the switch on: the next sample after it has the reversed rudder.
        assert_eq!(r.ended_by, EndedBy::Stop);
        match &reference {
            None => reference = Some(m),
            Some(first) => {
                for (a, b) in first.switch_times_s.iter().zip(&m.switch_times_s) {
                    assert!(
                        (a - b).abs() < 1e-9,
                        "switch times depend on the sample rate: {a} vs {b}"
                    );
                }
                for (a, b) in first.overshoot_deg.iter().zip(&m.overshoot_deg) {
                    assert!((a - b).abs() < 1e-9, "overshoots depend on the sample rate: {a} vs {b}");
                }
            }
        }
    }
    let m = reference.unwrap();
    // 10/10 of the default vehicle: the first overshoot is smaller than the later ones (it starts from rest).
    assert!(
        m.overshoot_deg[0] > 1.0 && m.overshoot_deg[0] < m.overshoot_deg[1],
        "{:?}",
        m.overshoot_deg
    );
    assert!((m.period_s.unwrap() - (m.switch_times_s[2] - m.switch_times_s[0])).abs() < 1e-12);
}

#[test]
fn zigzags_of_opposite_rudder_mirror_each_other() {
    let vehicle = fin(0.15, 0.0).apply(&Vehicle::default_remus()).unwrap();
    let plus = ZigzagSpec::default();
    let minus = ZigzagSpec {
        rudder_deg: -10.0,
        ..plus
    };
    let ((rp, mp), (rm, mm)) = (zigzag(&vehicle, &plus), zigzag(&vehicle, &minus));
    for (a, b) in mp.overshoot_deg.iter().zip(&mm.overshoot_deg) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    for (a, b) in mp.switch_times_s.iter().zip(&mm.switch_times_s) {
        assert!((a - b).abs() < 1e-9);
    }
    for (a, b) in rp.samples.iter().zip(&rm.samples) {
        assert!((a.state.attitude_rad.z + b.state.attitude_rad.z).abs() < 1e-9);
        assert!((a.state.position_m.y + b.state.position_m.y).abs() < 1e-9);
        assert!((a.actual.rudder_rad + b.actual.rudder_rad).abs() < 1e-12);
    }
}

#[test]
fn turn_metrics_do_not_depend_on_the_sample_rate() {
    let model = Model::new(&Vehicle::default_remus()).expect("the vehicle has a model");
    let at = |hz: f64| {
        run_turn(
            &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
            &TurnSpec {
                sample_interval_s: 1.0 / hz,
                ..Default::default()
            },
        )
        .unwrap()
        .metrics
    };
    let (fine, coarse) = (at(50.0), at(0.5));
    for (name, a, b) in [
        ("advance", fine.advance_m, coarse.advance_m),
        (
            "tactical diameter",
            fine.tactical_diameter_m,
            coarse.tactical_diameter_m,
        ),
        ("rise time", fine.rise_time_s, coarse.rise_time_s),
        ("settling", fine.settle_time_s, coarse.settle_time_s),
        ("radius", fine.radius_m, coarse.radius_m),
    ] {
        let (a, b) = (a.unwrap(), b.unwrap());
        assert!(
            (a - b).abs() < 1e-9 * (1.0 + a.abs()),
            "{name}: {a} at 50 Hz, {b} at 0.5 Hz"
        );
    }
    assert!((fine.yaw_rate_deg_s - coarse.yaw_rate_deg_s).abs() < 1e-12);
}

#[test]
fn the_pullout_decays_with_the_slow_sway_yaw_time_constant() {
    let vehicle = Vehicle::default_remus();
    let model = Model::new(&vehicle).expect("the vehicle has a model");
    let linear = HorizontalStability::of_straight_run(&model).unwrap();
    assert!(
        linear.stable() && linear.criterion > 0.0,
        "the default vehicle is straight-line stable"
    );
    let tau = linear.slow_time_constant_s();
    for spec in [PulloutSpec::default(), PulloutSpec::default().mirrored()] {
        let r = run(&vehicle, &spec.maneuver(Default::default()));
        let m = PulloutMetrics::from_run(&r, &spec);
        assert!(m.stable, "{m:?}");
        assert!(m.residual_yaw_rate_deg_s.abs() < 0.02 * m.yaw_rate_steady_deg_s.abs());
        assert!(m.yaw_rate_after_10s_deg_s.unwrap().abs() < 0.2 * m.yaw_rate_steady_deg_s.abs());
        let fitted = m.decay_time_constant_s.unwrap();
        assert!(
            (fitted - tau).abs() < 0.1 * tau,
            "fitted decay {fitted:.3} s vs slow eigenvalue's {tau:.3} s"
        );
    }
}

#[test]
fn a_depth_change_settles_within_its_band() {
    let vehicle = Vehicle::default_remus();
    for (from, to) in [(10.0, 20.0), (20.0, 10.0), (10.0, 11.0)] {
        let spec = DepthChangeSpec {
            from_m: Some(from),
            to_m: to,
            duration_s: 120.0,
            sample_rate_hz: 10.0,
        };
        let r = run(&vehicle, &spec.maneuver(Default::default()));
        let m = DepthChangeMetrics::from_run(&r, &spec);
        assert_eq!(r.ended_by, EndedBy::Duration);
        let settled = m
            .settling_time_s
            .unwrap_or_else(|| panic!("{from} → {to} never settles: {m:?}"));
        assert!(settled < 60.0, "{from} → {to}: settles at {settled} s");
        for s in r.samples.iter().filter(|s| s.time_s >= settled) {
            assert!((s.state.position_m.z - to).abs() <= m.settle_band_m + 1e-9);
        }
        assert!(m.depth_overshoot_pct < 5.0, "{m:?}");
        assert!((m.final_depth_m - to).abs() < 0.05);
    }
}

#[test]
fn a_tight_6dof_turn_holds_its_depth_and_stays_submerged_for_600_s() {
    let vehicle = Vehicle::default_remus();
    for rudder in [30.0, -30.0] {
        let spec = TurnSpec {
            rudder_deg: rudder,
            dof: Dof::Six,
            duration_s: 600.0,
            sample_interval_s: 0.1,
            ..Default::default()
        };
        let r = run(&vehicle, &spec.maneuver(Default::default()));
        assert_eq!(r.ended_by, EndedBy::Duration);
        assert!((r.end_time_s - 600.0).abs() < 1e-9);
        let m = TurnMetrics::from_run(&r);
        assert!(m.max_depth_deviation_m.unwrap() < 0.5, "rudder {rudder}: {m:?}");
        assert!(m.yaw_rate_deg_s.abs() > 15.0);
    }
    // Open loop, the positively buoyant vehicle rises out of its depth and broaches.
    let open = TurnSpec {
        rudder_deg: 30.0,
        dof: Dof::Six,
        duration_s: 600.0,
        open_loop: true,
        ..Default::default()
    };
    let r = run(&vehicle, &open.maneuver(Default::default()));
    assert_eq!(r.ended_by, EndedBy::Broached, "ended at {} s", r.end_time_s);
    let top = r.trajectory.state_at(r.end_time_s);
    assert!(
        (top.position_m.z - 0.5 * vehicle.hull.diameter_m).abs() < 0.5,
        "{top:?}"
    );
}

#[test]
fn a_rudder_rate_limit_delays_the_switch_as_computed_by_hand() {
    let mut vehicle = Vehicle::default_remus();
    vehicle.actuators.rudder_rate_deg_s = 10.0;
    let spec = ZigzagSpec {
        sample_rate_hz: 1000.0,
        ..Default::default()
    };
    let (r, m) = zigzag(&vehicle, &spec);
    // The first deflection ramps at 10 deg/s: 5° at 0.5 s, exactly, while far from the target.
    let at = |t: f64| r.samples[(t * 1000.0).round() as usize].actual.rudder_rad.to_degrees();
    assert!((at(0.5) - 5.0).abs() < 1e-3, "{}", at(0.5));
    assert!(r.samples[500].commanded.rudder_rad.to_degrees() == 10.0);
    // After the first switch the rudder runs from its angle then to −10° at 10 deg/s: it crosses 0 after
    // (angle at the switch)/rate.
    let t1 = m.switch_times_s[0];
    let angle_at_switch = at(t1);
    let crossing = r
        .samples
        .windows(2)
        .find(|w| w[0].time_s >= t1 && w[0].actual.rudder_rad > 0.0 && w[1].actual.rudder_rad <= 0.0)
        .unwrap()[1]
        .time_s;
    let by_hand = t1 + angle_at_switch / 10.0;
    assert!(
        (crossing - by_hand).abs() < 2e-3,
        "crossing at {crossing} s, by hand {by_hand} s"
    );
    // And the heading's response is slower than with the instantaneous rudder: a later first switch, larger overshoot.
    let (_, instant) = zigzag(&Vehicle::default_remus(), &spec);
    assert!(m.switch_times_s[0] > instant.switch_times_s[0] + 0.2);
    assert!(m.overshoot_deg[0] > instant.overshoot_deg[0]);
}

#[test]
fn deploying_the_fin_mid_turn_changes_the_yaw_rate_continuously_over_the_deploy_time() {
    let vehicle = fin(0.15, -10.0).apply(&Vehicle::default_remus()).unwrap();
    let mut bare = vehicle.clone();
    bare.dorsal_fin.deployed = false;
    let mut m = TurnSpec {
        sample_interval_s: 0.001,
        ..Default::default()
    }
    .maneuver(Default::default());
    m.steps.push(Step {
        label: Some("erect the fin".into()),
        when: Trigger::TimeS(30.0),
        dorsal: Some(FinCommand::Deploy),
        ..Default::default()
    });
    let r = run(&bare, &m);
    let deploy = bare.actuators.dorsal_deploy_time_s;
    let sample = |t: f64| &r.samples[(t / 0.001).round() as usize];
    assert_eq!(sample(29.999).fin_fraction, 0.0);
    assert!((sample(30.0 + 0.5 * deploy).fin_fraction - 0.5).abs() < 1e-9);
    assert_eq!(sample(30.0 + deploy).fin_fraction, 1.0);
    // Continuous: no jump between consecutive samples larger than the turn's own smooth changes.
    let worst_jump = r
        .samples
        .windows(2)
        .filter(|w| w[0].time_s > 29.0 && w[1].time_s < 34.0)
        .map(|w| (w[1].state.rate_rad_s.z - w[0].state.rate_rad_s.z).abs())
        .fold(0.0, f64::max);
    assert!(
        worst_jump.to_degrees() < 0.01,
        "yaw rate jumps by {} deg/s",
        worst_jump.to_degrees()
    );
    // The turn ends as the erected vehicle's steady turn: the counter-rotated fin speeds it up.
    let bare_steady = run_turn(
        &Simulator::new(bare.clone()).expect("the vehicle is valid"),
        &TurnSpec::default(),
    )
    .unwrap()
    .metrics
    .yaw_rate_deg_s;
    let fin_steady = run_turn(
        &Simulator::new(vehicle.clone()).expect("the vehicle is valid"),
        &TurnSpec::default(),
    )
    .unwrap()
    .metrics
    .yaw_rate_deg_s;
    let end = r.last().state.rate_rad_s.z.to_degrees();
    assert!(fin_steady > bare_steady + 0.5);
    assert!(
        (end - fin_steady).abs() < 0.05,
        "end {end}, erected steady {fin_steady}, bare {bare_steady}"
    );
    let before = sample(29.9).state.rate_rad_s.z.to_degrees();
    assert!((before - bare_steady).abs() < 0.05);
}

#[test]
fn the_heading_autopilot_steps_without_much_overshoot() {
    let vehicle = Vehicle::default_remus();
    for dof in [Dof::Three, Dof::Six] {
        let mut m = TurnSpec {
            rudder_deg: 0.0,
            dof,
            duration_s: 60.0,
            sample_interval_s: 0.1,
            ..Default::default()
        }
        .maneuver(Default::default());
        m.steps = vec![Step {
            when: Trigger::TimeS(0.0),
            rudder: Some(RudderCommand::HeadingDeg(30.0)),
            ..Default::default()
        }];
        let r = run(&vehicle, &m);
        let peak = r
            .trajectory
            .max(0.0, 60.0, |s| s.attitude_rad.z.to_degrees())
            .unwrap()
            .1;
        assert!(peak < 30.0 * 1.06, "{dof:?}: heading peaks at {peak}°");
        let end = r.last().state.attitude_rad.z.to_degrees();
        assert!((end - 30.0).abs() < 0.6, "{dof:?}: heading {end}° after 60 s");
    }
}

#[test]
fn the_nomoto_model_fitted_to_a_zigzag_reproduces_its_heading() {
    // T·ṙ + r = K·δ fitted by least squares to the 10/10 zig-zag, then integrated under the same rudder history: it
    // follows the full model's heading and yaw rate to within a quarter of their swing (17 % and 14 % for the default,
    // 10 % for the published preset). Its K, T are not the linear model's: the zig-zag is far outside the linear
    // range (docs/stability.md).
    for vehicle in [
        Vehicle::default_remus(),
        Vehicle::preset("remus100-trakht2019-published").unwrap(),
    ] {
        let spec = ZigzagSpec::default();
        let r = run(&vehicle, &spec.maneuver(Default::default()));
        let (k, t) = nomoto_fit(&r).expect("a fit");
        assert!(k > 0.0 && t > 0.0, "K = {k}, T = {t}");
        let (mut yaw_rate, mut heading, mut worst, mut swing) = (0.0, 0.0, 0.0f64, 0.0f64);
        let (mut worst_rate, mut peak_rate) = (0.0f64, 0.0f64);
        for pair in r.samples.windows(2) {
            let dt = pair[1].time_s - pair[0].time_s;
            // Exact step of the first-order lag for the rudder held over the interval.
            let target = k * pair[0].actual.rudder_rad;
            let decay = (-dt / t).exp();
            heading += target * dt + (yaw_rate - target) * t * (1.0 - decay);
            yaw_rate = target + (yaw_rate - target) * decay;
            let actual = pair[1].state.attitude_rad.z - r.initial_heading_rad;
            worst = worst.max((heading - actual).abs());
            swing = swing.max(actual.abs());
            worst_rate = worst_rate.max((yaw_rate - pair[1].state.rate_rad_s.z).abs());
            peak_rate = peak_rate.max(pair[1].state.rate_rad_s.z.abs());
        }
        assert!(
            worst < 0.25 * swing,
            "{}: worst heading error {worst} of a {swing} rad swing",
            vehicle.name
        );
        assert!(
            worst_rate < 0.25 * peak_rate,
            "{}: worst yaw-rate error {worst_rate} of {peak_rate}",
            vehicle.name
        );
    }
}

#[test]
fn a_quarter_of_the_thrust_settles_at_half_the_speed_and_an_out_of_range_thrust_is_named() {
    // The hull's axial drag is quadratic in speed (eq. 84–85): a quarter of the cruise thrust balances it at half
    // the cruise speed, within the few per cent the fins' and the hull's other drag terms move it.
    let vehicle = Vehicle::default_remus();
    let straight = |thrust: Option<f64>| {
        let mut m = Maneuver::new("thrust".into(), Default::default(), Dof::Three, 200.0, 1.0, Vec::new());
        m.steps.push(Step {
            when: Trigger::TimeS(0.0),
            thrust_fraction: thrust,
            ..Default::default()
        });
        let r = run(&vehicle, &m);
        let last = r.samples.last().unwrap();
        (last.state.velocity_m_s.x, last.actual.thrust_fraction)
    };
    let (cruise, one) = straight(None);
    let (quarter, fraction) = straight(Some(0.25));
    assert_eq!((one, fraction), (1.0, 0.25));
    assert!((quarter / cruise - 0.5).abs() < 0.03, "{quarter} / {cruise} m/s");
    for bad in [-0.1, 3.5, f64::NAN] {
        let mut m = Maneuver::new("thrust".into(), Default::default(), Dof::Three, 10.0, 1.0, Vec::new());
        m.steps.push(Step {
            when: Trigger::TimeS(0.0),
            thrust_fraction: Some(bad),
            ..Default::default()
        });
        let e = Simulator::new(vehicle.clone())
            .unwrap()
            .run(&m)
            .unwrap_err()
            .to_string();
        assert!(e.contains("step[0].thrust_fraction"), "{bad}: {e}");
    }
}
