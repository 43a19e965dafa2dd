//! Physical consistency of a vehicle, checked once when it is loaded, after the ranges of its fields: values that
//! are each in range can still make no physical sense together (a hull too fat for its length, a fin of no span,
//! no thrust). Each failure names the input fields it comes from and why, instead of a NaN coefficient or a
//! simulation that diverges at t = 0.

use nalgebra::Matrix6;

use super::motion::{Model, ModelError, State};
use super::table::coefficient_table;
use super::vehicle::{Vehicle, VehicleError};

/// Usable effective aspect ratios 2b²/S of a fin: the lifting-line slope of eq. 61 and the induced drag of eq. 65
/// are meaningless far outside this band.
const ASPECT_RATIO: (f64, f64) = (0.05, 100.0);
/// Straight-run speeds a vehicle may have (m/s).
const STEADY_SPEED_M_S: (f64, f64) = (0.05, 20.0);

fn inconsistent(fields: &str, reason: String) -> VehicleError {
    VehicleError::Inconsistent {
        fields: fields.to_string(),
        reason,
    }
}

/// Checks what the field ranges cannot: usable fins, a prolate fitted spheroid, finite coefficients, a
/// positive-definite mass matrix, a straight-run speed that exists and a finite right-hand side there.
pub fn check(vehicle: &Vehicle) -> Result<(), VehicleError> {
    if checked_last(vehicle) {
        return Ok(());
    }
    check_fins(vehicle)?;
    check_model(&Model::new(vehicle).map_err(model_error)?)?;
    remember_checked(vehicle);
    Ok(())
}

thread_local! {
    /// The last vehicle that passed the checks on this thread: a file loaded and then given to a simulator, or a
    /// fin override that changes nothing, is checked once (the checks derive a model: most of a short run's
    /// start-up).
    static LAST_CHECKED: std::cell::RefCell<Option<Vehicle>> = const { std::cell::RefCell::new(None) };
}

/// Whether `vehicle` is the last one that passed the checks on this thread (the checks are a pure function of it).
pub fn checked_last(vehicle: &Vehicle) -> bool {
    LAST_CHECKED.with_borrow(|last| last.as_ref() == Some(vehicle))
}

/// Remembers `vehicle` as one that passed the checks.
pub fn remember_checked(vehicle: &Vehicle) {
    LAST_CHECKED.set(Some(vehicle.clone()));
}

/// A model that cannot be derived, as an inconsistency of the fields it comes from.
pub fn model_error(e: ModelError) -> VehicleError {
    inconsistent("mass, hull.diameter_m", e.to_string())
}

/// The fins' aspect ratios within the range where the fin lift holds.
pub fn check_fins(vehicle: &Vehicle) -> Result<(), VehicleError> {
    let ventral = vehicle
        .ventral_fin
        .as_ref()
        .map(|f| ("ventral_fin", f.span_m, f.area_m2));
    let fins = [
        ("rudder", vehicle.rudder.span_m, vehicle.rudder.area_m2),
        ("stern_plane", vehicle.stern_plane.span_m, vehicle.stern_plane.area_m2),
        ("dorsal_fin", vehicle.dorsal_fin.span_m, vehicle.dorsal_fin.area_m2),
    ];
    for (name, span, area) in fins.into_iter().chain(ventral) {
        let aspect = 2.0 * span * span / area;
        if !(aspect >= ASPECT_RATIO.0 && aspect <= ASPECT_RATIO.1) {
            return Err(inconsistent(
                &format!("{name}.span_m, {name}.area_m2"),
                format!(
                    "span {span:.4e} m and area {area:.4e} m² give an effective aspect ratio 2b²/S = {aspect:.3e}, \
                     outside [{}, {}] where the fin lift of eq. 61–65 holds",
                    ASPECT_RATIO.0, ASPECT_RATIO.1
                ),
            ));
        }
    }
    Ok(())
}

/// The checks of [`check`] that need the vehicle's derived model, on a model derived already (the fin as the
/// vehicle has it).
pub fn check_model(model: &Model) -> Result<(), VehicleError> {
    let spheroid = model.coefficients.added_mass.ellipsoid;
    if !(spheroid.semi_minor_m > 0.0 && spheroid.semi_minor_m < spheroid.semi_major_m) {
        return Err(inconsistent(
            "hull.diameter_m, hull.nose_length_m, hull.midbody_length_m, hull.tail_length_m, stations",
            format!(
                "the spheroid fitted to the hull (a = {:.4} m, b = {:.4} m) is not prolate, so Xu̇ (eq. 25–28) has no \
                 value: the hull is too fat for its length between the stations",
                spheroid.semi_major_m, spheroid.semi_minor_m
            ),
        ));
    }
    if let Some(bad) = coefficient_table(model)
        .iter()
        .find(|e| !e.value.is_finite() && e.key != "steady_speed")
    {
        return Err(inconsistent(
            "hull, stations, mass, fins",
            format!(
                "the derived coefficient {} ({}) is not finite",
                bad.key, bad.description
            ),
        ));
    }
    let m: &Matrix6<f64> = model.mass_matrix();
    let symmetric = (m + m.transpose()) * 0.5;
    if symmetric.cholesky().is_none() {
        return Err(inconsistent(
            "mass, hull.diameter_m",
            "the mass matrix M_RB + M_A is not positive definite (check the inertias and the centre of gravity \
             against the added mass)"
                .into(),
        ));
    }
    let speed = model.steady_speed_m_s();
    if !(speed >= STEADY_SPEED_M_S.0 && speed <= STEADY_SPEED_M_S.1) {
        return Err(inconsistent(
            "propulsion.cruise_speed_m_s, drag.axial_cd",
            format!(
                "the straight-run speed where thrust balances drag is {speed:.3e} m/s, outside [{}, {}] m/s (the \
                 thrust is −Xuu·u_c², eq. 84: a zero axial drag or cruise speed gives no thrust)",
                STEADY_SPEED_M_S.0, STEADY_SPEED_M_S.1
            ),
        ));
    }
    let rhs = model.derivative_6dof(&State::straight(speed).to_array6(), &model.controls(0.0));
    if rhs.iter().any(|v| !v.is_finite()) {
        return Err(inconsistent(
            "hull, mass, fins",
            format!("the equations of motion are not finite on the straight run at {speed:.3} m/s"),
        ));
    }
    Ok(())
}
