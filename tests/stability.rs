//! The linearisation against the nonlinear model and against independent expectations: the small-rudder response,
//! a decaying perturbation, the criterion's sign over fin configurations, analytic derivatives, a retracted fin.

use dorsal::analysis::stability::{force_jacobian, rhs_jacobian, HorizontalStability, Stability};
use dorsal::analysis::trim::straight_run;
use dorsal::maneuvers::turn::{run_turn, TurnSpec};
use dorsal::model::forces::Controls;
use dorsal::model::motion::{Dof, Model, State};
use dorsal::model::vehicle::{DorsalOverride, Vehicle, PRESET_NAMES};
use dorsal::model::Tolerances;
use dorsal::Simulator;
use nalgebra::{Matrix2, Vector2};

fn model(preset: &str) -> Model {
    Model::new(&Vehicle::preset(preset).unwrap()).expect("the vehicle has a model")
}

fn with_fin(preset: &str, x_m: f64, angle_deg: f64) -> Model {
    let dorsal = DorsalOverride {
        x_m: Some(x_m),
        angle_deg: Some(angle_deg),
        ..Default::default()
    };
    Model::new(&dorsal.apply(&Vehicle::preset(preset).unwrap()).unwrap()).expect("the vehicle has a model")
}

/// The relative gap between K·δ and the nonlinear model's steady yaw rate at δ.
fn gain_gap(model: &Model, s: &HorizontalStability, rudder_deg: f64) -> f64 {
    let turn = run_turn(
        &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
        &TurnSpec {
            rudder_deg,
            duration_s: 40.0 * s.slow_time_constant_s(),
            tolerances: Tolerances {
                absolute: 1e-14,
                relative: 1e-11,
            },
            ..Default::default()
        },
    )
    .unwrap();
    let r = turn.metrics.yaw_rate_deg_s.to_radians();
    (s.nomoto_k_per_s * rudder_deg.to_radians() - r) / r
}

#[test]
fn k_delta_is_the_small_rudder_limit_of_the_nonlinear_turn() {
    // The presets are only weakly straight-line stable (C′ of order 1e-5), so the quadratic cross-flow damping,
    // absent from the linearisation, already slows a 0.5° turn to a fraction of K·δ (0.41 for the default
    // vehicle). The linear model is the limit δ → 0: its gap to the nonlinear turn shrinks in proportion to δ
    // (the first neglected term is v|v|), and at 0.0001° it is within 1 % for every preset, bare and with a fin.
    for preset in PRESET_NAMES {
        for m in [model(preset), with_fin(preset, 0.15, 0.0)] {
            let s = HorizontalStability::of_straight_run(&m).unwrap();
            if !s.stable() {
                // Prestero's published table is straight-line unstable: no steady small-rudder turn to compare.
                assert!(s.criterion < 0.0 && preset.ends_with("-table"), "{preset}");
                continue;
            }
            let coarse = gain_gap(&m, &s, 1e-3);
            let fine = gain_gap(&m, &s, 1e-4);
            assert!(fine.abs() < 0.01, "{preset}: K·δ off by {fine} at 0.0001°");
            let ratio = coarse / fine;
            assert!(
                (7.0..13.0).contains(&ratio),
                "{preset}: gap {coarse} at 0.001°, {fine} at 0.0001°"
            );
        }
    }
}

#[test]
fn a_small_sway_perturbation_decays_as_the_eigenvalues_say() {
    for preset in PRESET_NAMES {
        let m = model(preset);
        let s = HorizontalStability::of_straight_run(&m).unwrap();
        let mass = m.mass_matrix();
        let m_h = Matrix2::new(mass[(1, 1)], mass[(1, 5)], mass[(5, 1)], mass[(5, 5)]);
        let a = m_h.try_inverse().unwrap() * s.n_h;
        let u0 = s.trim.speed_m_s;
        let x0 = Vector2::new(1e-5 * u0, 0.0);
        let mut y = State::straight(u0).to_array3();
        y[4] = x0.x;
        let controls = m.controls(0.0);
        let h = 0.002;
        let mut t = 0.0;
        // An unstable vehicle's perturbation grows out of the linear range: compare its first seconds.
        let checks: &[f64] = if s.stable() {
            &[0.5, 2.0, 10.0, 30.0]
        } else {
            &[0.5, 1.0, 2.0]
        };
        for &check_s in checks {
            while t < check_s - 1e-9 {
                y = rk4_step(|_, y| m.derivative_3dof(y, &controls), t, &y, h);
                t += h;
            }
            let linear = (a * t).exp() * x0;
            for (name, nonlinear, lin, scale) in [("v", y[4], linear.x, x0.x), ("r", y[5], linear.y, x0.x / 0.1)] {
                assert!(
                    (nonlinear - lin).abs() < 2e-3 * scale,
                    "{preset} at {t} s: {name} {nonlinear:e} vs linear {lin:e}"
                );
            }
        }
    }
}

#[test]
fn the_criterion_is_positive_exactly_when_both_sway_yaw_eigenvalues_are_negative() {
    let mut checked = 0;
    let mut unstable = Vec::new();
    for preset in PRESET_NAMES {
        let base = Vehicle::preset(preset).unwrap();
        for area_m2 in [0.002, 0.005, 0.01, 0.02, 0.04] {
            // Fin positions across the hull stretch its chord fits on.
            let chord = area_m2 / base.dorsal_fin.span_m;
            let (aft, fwd) = (
                base.stations.tail_end_x_m + chord / 2.0,
                base.stations.nose_tip_x_m - chord / 2.0,
            );
            for i in 0..=12 {
                for angle_deg in [-10.0, 0.0, 10.0] {
                    let x_m = aft + (fwd - aft) * f64::from(i) / 12.0;
                    let dorsal = DorsalOverride {
                        x_m: Some(x_m.clamp(aft + 1e-3, fwd - 1e-3)),
                        area_m2: Some(area_m2),
                        angle_deg: Some(angle_deg),
                        ..Default::default()
                    };
                    let Ok(vehicle) = dorsal.apply(&base) else { continue };
                    let m = Model::new(&vehicle).expect("the vehicle has a model");
                    let Ok(s) = HorizontalStability::of_straight_run(&m) else {
                        continue;
                    };
                    assert_eq!(
                        s.criterion > 0.0,
                        s.stable(),
                        "{preset}, fin {area_m2} m² at {x_m} m, {angle_deg}°: C = {}, λ = {:?}",
                        s.criterion,
                        s.eigenvalues
                    );
                    checked += 1;
                    if !s.stable() {
                        unstable.push((preset, area_m2, x_m, angle_deg));
                    }
                }
            }
        }
    }
    assert!(checked > 500, "only {checked} configurations trimmed");
    // Unstable configurations exist, so the agreement is checked on both sides: Prestero's published table is
    // unstable everywhere, and his geometry with a large fin (≥ 0.02 m²) at some positions. Trakht's vehicles stay
    // stable wherever the fin sits: it adds sway damping, and its N_v is outweighed by Y_v·N_r (docs/stability.md).
    assert!(unstable.iter().any(|u| u.0 == "remus100-prestero2001-table"));
    assert!(unstable.iter().any(|u| u.0 == "remus100-prestero2001"));
    assert!(
        unstable.iter().all(|u| !u.0.starts_with("remus100-trakht")),
        "{unstable:?}"
    );
}

#[test]
fn numerical_derivatives_equal_the_analytic_linear_terms_of_the_force_families() {
    for preset in PRESET_NAMES {
        for m in [model(preset), with_fin(preset, 0.15, 0.0)] {
            let c = &m.coefficients;
            if let Some(t) = &c.published_table {
                // Prestero's form: Y_v = Yuv·u, Y_r = (Yur − m)·u, N_v = Nuv·u, N_r = Nur·u, Y_δ = −Yuudr·u²
                // (his δr is −δr), plus the dorsal fin's lift when it is erected.
                let u = m.steady_speed_m_s();
                let j = force_jacobian(&m, &State::straight(u), &Controls::default());
                let fin = c.dorsal.as_ref().map_or((0.0, 0.0), |d| {
                    let k =
                        -0.5 * c.density_kg_m3 * d.surface.area_m2 * u * (d.surface.lift_slope_per_rad + d.surface.cd0);
                    (k, d.surface.x_m)
                });
                for (name, row, col, value) in [
                    ("Y_v", 1, 1, t.Yuv * u + fin.0),
                    ("Y_r", 1, 5, (t.Yur - c.mass_kg) * u + fin.1 * fin.0),
                    ("N_v", 5, 1, t.Nuv * u + fin.1 * fin.0),
                    ("N_r", 5, 5, t.Nur * u + fin.1 * fin.1 * fin.0),
                    ("Y_δr", 1, 8, -t.Yuudr * u * u),
                    ("N_δr", 5, 8, -t.Nuudr * u * u),
                    ("Z_w", 2, 2, t.Zuw * u),
                    ("M_q", 4, 4, t.Muq * u),
                ] {
                    // The central difference of Nrr·r|r| is off by Nrr·h = 9.4e-6 (Nrr = −94): the bound allows it.
                    let bound = 2e-5 * value.abs().max(1.0);
                    assert!(
                        (j[(row, col)] - value).abs() < bound,
                        "{preset}: {name} {} vs {value}",
                        j[(row, col)]
                    );
                }
                continue;
            }
            let u = m.steady_speed_m_s();
            let state = State::straight(u);
            let j = force_jacobian(&m, &state, &Controls::default());
            let half_rho = 0.5 * c.density_kg_m3;
            // Each fin at 0°, V = 0: F = −½ρA·u·(CLα + CD0)·V_f and −½ρA·u²·CLα per rad.
            let fin = |s: &dorsal::model::LiftingSurface, area: f64| {
                (
                    -half_rho * area * u * (s.lift_slope_per_rad + s.cd0),
                    -half_rho * area * u * u * s.lift_slope_per_rad,
                )
            };
            let (kr, kr_delta) = fin(&c.rudder, 2.0 * c.rudder.area_m2);
            let (ks, ks_delta) = fin(&c.stern_plane, 2.0 * c.stern_plane.area_m2);
            let (xr, xs) = (c.rudder.x_m, c.stern_plane.x_m);
            let (kd, xd) = c
                .dorsal
                .as_ref()
                .map_or((0.0, 0.0), |d| (fin(&d.surface, d.surface.area_m2).0, d.surface.x_m));
            let mass = c.mass_kg;
            let a = &c.added_mass;
            let expected = [
                // (row, column, value): Y, N against v, r, δr; Z, M against w, q, θ, δs.
                ("Y_v", 1, 1, c.yuv_body * u + kr + kd),
                ("Y_r", 1, 5, -mass * u + a.x_udot * u + xr * kr + xd * kd),
                (
                    "N_v",
                    5,
                    1,
                    c.x_cp_m * c.yuv_body * u + c.nuv_munk * u + xr * kr + xd * kd,
                ),
                ("N_r", 5, 5, c.convective.y_rdot * u + xr * xr * kr + xd * xd * kd),
                ("Y_δr", 1, 8, kr_delta),
                ("N_δr", 5, 8, xr * kr_delta),
                ("Z_w", 2, 2, c.zuw_body * u + ks),
                ("Z_q", 2, 4, mass * u - a.x_udot * u - xs * ks),
                ("M_w", 4, 2, -c.x_cp_m * c.zuw_body * u + c.muw_munk * u - xs * ks),
                ("M_q", 4, 4, -c.convective.z_qdot * u + xs * xs * ks),
                // M = −(z_G·W − z_B·B)·sin θ − (x_G·W − x_B·B)·cos θ·cos φ: at θ = 0 only the first term varies.
                (
                    "M_θ",
                    4,
                    7,
                    -(c.center_of_gravity_m.z * c.weight_n - c.center_of_buoyancy_m.z * c.buoyancy_n),
                ),
                ("Z_δs", 2, 9, ks_delta),
                ("M_δs", 4, 9, -xs * ks_delta),
            ];
            for (name, row, col, value) in expected {
                let numerical = j[(row, col)];
                assert!(
                    (numerical - value).abs() < 1e-6 * value.abs().max(1.0),
                    "{preset}: {name} numerical {numerical} vs analytic {value}"
                );
            }
            // The right-hand side's Jacobian is M⁻¹ times the force Jacobian in the velocity block.
            let trim = straight_run(&m, None, Dof::Six).unwrap();
            let (a12, _) = rhs_jacobian(&m, &trim);
            let forces = force_jacobian(&m, &trim.state, &trim.controls);
            let inverse = m.mass_matrix().try_inverse().unwrap();
            for (col, state_col) in [(0, 6), (1, 7), (2, 8), (3, 9), (4, 10), (5, 11)] {
                let expected = inverse * forces.column(col);
                for row in 0..6 {
                    let got = a12[(6 + row, state_col)];
                    assert!(
                        (got - expected[row]).abs() < 1e-6 * expected[row].abs().max(1.0),
                        "{preset}: A[{}, {state_col}] = {got} vs M⁻¹·∂τ/∂ν = {}",
                        6 + row,
                        expected[row]
                    );
                }
            }
        }
    }
}

#[test]
fn a_retracted_fin_leaves_every_eigenvalue_identical() {
    for preset in PRESET_NAMES {
        let bare = Stability::analyse(&model(preset), None).unwrap();
        let mut vehicle = Vehicle::preset(preset).unwrap();
        vehicle.dorsal_fin.x_m = 0.3;
        vehicle.dorsal_fin.angle_deg = 15.0;
        vehicle.dorsal_fin.area_m2 *= 2.0;
        vehicle.dorsal_fin.deployed = false;
        let retracted = Stability::analyse(&Model::new(&vehicle).expect("the vehicle has a model"), None).unwrap();
        assert_eq!(bare, retracted, "{preset}");
        // And an erected fin does change them.
        let erected = Stability::analyse(&with_fin(preset, 0.15, 0.0), None).unwrap();
        assert_ne!(bare.horizontal.eigenvalues, erected.horizontal.eigenvalues);
    }
}

#[test]
fn mirrored_fin_angles_mirror_the_trim_and_keep_the_eigenvalues() {
    for preset in PRESET_NAMES {
        let plus = Stability::analyse(&with_fin(preset, 0.15, 8.0), None).unwrap();
        let minus = Stability::analyse(&with_fin(preset, 0.15, -8.0), None).unwrap();
        let (tp, tm) = (&plus.horizontal.trim, &minus.horizontal.trim);
        assert!(tp.controls.rudder_rad.abs() > 1e-3, "an angled fin needs a rudder trim");
        assert!((tp.controls.rudder_rad + tm.controls.rudder_rad).abs() < 1e-9);
        assert!((tp.state.velocity_m_s.y + tm.state.velocity_m_s.y).abs() < 1e-9);
        for (p, m) in plus.horizontal.eigenvalues.iter().zip(&minus.horizontal.eigenvalues) {
            assert!((p - m).norm() < 1e-6 * p.norm(), "{preset}: {p} vs {m}");
        }
    }
}

#[test]
fn the_6dof_system_has_the_decoupled_sway_yaw_and_heave_pitch_eigenvalues_nearby() {
    // The full system couples the planes through z_G and the trim's roll; each decoupled eigenvalue should have a
    // 6-DOF eigenvalue within 15 %. (Where a sway–yaw and a heave–pitch eigenvalue nearly coincide, as the fast
    // pair of the published preset, the coupling mixes their eigenvectors, so the labels are not asserted.)
    for preset in PRESET_NAMES {
        let s = Stability::analyse(&model(preset), None).unwrap();
        assert_eq!(s.six_dof.len(), 8);
        if !(s.horizontal.stable() && s.vertical.stable()) {
            // The published table's unstable modes couple strongly through the trim's roll and planes.
            continue;
        }
        for d in s.horizontal.eigenvalues.iter().chain(&s.vertical.eigenvalues) {
            assert!(
                s.six_dof.iter().any(|m| (m.eigenvalue - d).norm() < 0.15 * d.norm()),
                "{preset}: no 6-DOF eigenvalue near {d}: {:?}",
                s.six_dof
            );
        }
        assert!(s
            .six_dof
            .iter()
            .any(|m| m.kind.name() == "roll" && m.eigenvalue.im.abs() > 1.0));
    }
}

#[test]
fn sway_yaw_eigenvalues_match_an_independent_implementation() {
    // From a separate Python script (kept outside the project, described in docs/stability.md): the classic linear
    // derivatives written out by hand from the force families, the fin lift slopes computed from the planform, the
    // hull's added-mass integrals from `dorsal coeffs --json`, the 2×2 eigenvalues from the characteristic
    // polynomial. The fin is the vehicle file's, erected at x = 0.15 m, 0°.
    let independent = [
        ("remus100-trakht2019", false, [-0.09192, -2.04322]),
        ("remus100-trakht2019", true, [-0.14580, -2.23908]),
        ("remus100-trakht2019-published", false, [-0.48842, -2.16115]),
        ("remus100-trakht2019-published", true, [-0.54388, -2.26013]),
        ("remus100-prestero2001", false, [-0.03110, -2.35804]),
        ("remus100-prestero2001", true, [-0.03371, -2.63532]),
    ];
    for (preset, fin, expected) in independent {
        let m = if fin {
            with_fin(preset, 0.15, 0.0)
        } else {
            model(preset)
        };
        let s = HorizontalStability::of_straight_run(&m).unwrap();
        for (got, want) in s.eigenvalues.iter().zip(expected) {
            assert!(
                got.im == 0.0 && (got.re - want).abs() < 0.01 * want.abs(),
                "{preset} fin {fin}: {got} vs {want}"
            );
        }
    }
}

/// One classical fourth-order Runge–Kutta step of size h: an integrator apart from the engine's, for the check
/// against the linear model.
fn rk4_step<const N: usize>(mut f: impl FnMut(f64, &[f64; N]) -> [f64; N], t: f64, y: &[f64; N], h: f64) -> [f64; N] {
    let stage = |k: &[f64; N], c: f64| std::array::from_fn(|i| y[i] + c * h * k[i]);
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &stage(&k1, 0.5));
    let k3 = f(t + 0.5 * h, &stage(&k2, 0.5));
    let k4 = f(t + h, &stage(&k3, 1.0));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}
