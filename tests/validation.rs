//! The reference checks of `../shared/reference/validation-public.md` §1 (thesis inputs) and §2 (Prestero's
//! geometry), as numbers with tolerances.

use dorsal::model::motion::Model;
use dorsal::model::vehicle::Vehicle;

fn within(name: &str, value: f64, expected: f64, tolerance: f64) {
    assert!(
        (value - expected).abs() <= tolerance,
        "{name}: got {value}, expected {expected} ± {tolerance}"
    );
}

fn within_pct(name: &str, value: f64, expected: f64, pct: f64) {
    within(name, value, expected, expected.abs() * pct / 100.0);
}

fn trakht() -> Model {
    Model::new(&Vehicle::preset("remus100-trakht2019").unwrap()).expect("the vehicle has a model")
}

fn prestero() -> Model {
    Model::new(&Vehicle::preset("remus100-prestero2001").unwrap()).expect("the vehicle has a model")
}

#[test]
fn frontal_area() {
    within("Af", trakht().coefficients.frontal_area_m2, 0.028652, 5e-6);
}

#[test]
fn axial_drag() {
    within("Xuu", trakht().coefficients.xuu, -2.9368, 5e-4);
}

#[test]
fn thrust() {
    within("X_prop", trakht().coefficients.x_prop_n, 6.6079, 5e-4);
}

#[test]
fn propeller_roll_torque() {
    within("K_prop", trakht().coefficients.k_prop_nm, -0.541, 5e-4);
}

#[test]
fn hoerner_body_lift_slope() {
    within("Cyβ", trakht().coefficients.cy_beta_per_rad, 0.17189, 5e-5);
}

#[test]
fn body_lift() {
    let c = trakht().coefficients;
    within("Yuv_b", c.yuv_body, -22.4, 0.05);
    assert_eq!(c.zuw_body, c.yuv_body);
    within("l", c.length_m, 1.3327, 1e-4);
}

#[test]
fn body_lift_centre_of_pressure() {
    within("x_cp", trakht().coefficients.x_cp_m, -0.255, 0.002);
}

#[test]
fn fin_aspect_ratio_and_lift_slope() {
    let c = trakht().coefficients;
    within("AR", c.rudder.aspect_ratio, 2.8685, 5e-4);
    within("CLα", c.rudder.lift_slope_per_rad, 3.4746, 5e-4);
}

#[test]
fn hull_plan_area_and_volume() {
    let c = trakht().coefficients;
    within("plan area", c.plan_area_m2, 0.2264, 5e-4);
    within("volume", c.volume_m3, 0.03165, 5e-5);
}

#[test]
fn straight_run_speed() {
    // Thrust 6.6079 N against hull drag plus the CD0 skin drag of all four tail fins.
    within("u_ss", trakht().steady_speed_m_s(), 1.4390, 5e-4);
}

#[test]
fn prestero_added_mass_from_strip_theory() {
    let a = prestero().coefficients.added_mass;
    within_pct("Yv̇", a.y_vdot, -35.5, 3.0);
    within_pct("Zẇ", a.z_wdot, -35.5, 3.0);
    within_pct("Yṙ", a.y_rdot, 1.93, 3.0);
    within_pct("Nv̇", a.n_vdot, 1.93, 3.0);
    within_pct("Zq̇", a.z_qdot, -1.93, 3.0);
    within_pct("Mẇ", a.m_wdot, -1.93, 3.0);
    within_pct("Mq̇", a.m_qdot, -4.88, 3.0);
    within_pct("Nṙ", a.n_rdot, -4.88, 3.0);
    within_pct("Kṗ", a.k_pdot, -0.0141, 3.0);
}

#[test]
fn prestero_crossflow_reduction() {
    let d = prestero().coefficients.drag_reductions;
    within_pct("Yvv", d.yvv, -131.0, 3.0);
    within_pct("Zww", d.zww, -131.0, 3.0);
}

#[test]
fn prestero_munk_coefficient() {
    let c = prestero().coefficients;
    within_pct("Xu̇", c.added_mass.x_udot, -0.93, 3.0);
    within_pct("Nuv_a", c.nuv_munk, -34.6, 3.0);
}
