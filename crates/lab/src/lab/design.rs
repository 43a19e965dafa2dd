//! The lab's fin designer (issue 31, `docs/design.md`): the Pareto front of a turn's radius against the straight
//! run's drag over the dorsal fin's x and angle, for the session's vehicle, from the optimiser of `dorsal design`
//! (on the page, on its one thread).

use dorsal_core::model::vehicle::Vehicle;

/// One design of the front: the dorsal fin's x (m) and angle (deg), the turn's radius (m) and the straight run's
/// drag increase over the bare vehicle's (%).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontPoint {
    /// Fin x (m).
    pub x_m: f64,
    /// Fin angle (deg).
    pub angle_deg: f64,
    /// Turning radius (m).
    pub radius_m: f64,
    /// Straight-run drag increase (%).
    pub drag_increase_pct: f64,
}

/// A front, with what it was designed for.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignFront {
    /// The turn's rudder (deg).
    pub rudder_deg: f64,
    /// The front, sorted by radius.
    pub points: Vec<FrontPoint>,
    /// The bare vehicle's radius (m).
    pub bare_radius_m: f64,
    /// The runs it made.
    pub runs: usize,
}

/// The lab's budget (runs): a tenth of a second of the native lab's time.
pub const LAB_BUDGET: usize = 120;

/// The bounds of the lab's design: fin x (m) and angle (deg).
pub const X_BOUNDS_M: (f64, f64) = (-0.3, 0.4);
/// The angle's bounds (deg).
pub const ANGLE_BOUNDS_DEG: (f64, f64) = (-20.0, 20.0);

/// The front of `vehicle`'s turn at `rudder_deg` (3-DOF, 10 Hz output) over the dorsal fin's x and angle, its
/// planform and any ventral fin as the vehicle has them.
pub fn design_front(vehicle: &Vehicle, rudder_deg: f64) -> Result<DesignFront, String> {
    use dorsal_core::studies::design::{design, DesignSpec, Goal, Objective, Variable};
    let (x, angle) = (X_BOUNDS_M, ANGLE_BOUNDS_DEG);
    let mut spec = DesignSpec::tightest_turn(
        rudder_deg,
        vec![
            Variable::new("dorsal_x", x.0, x.1),
            Variable::new("dorsal_angle", angle.0, angle.1),
        ],
        LAB_BUDGET,
    )
    .map_err(|e| e.to_string())?;
    spec.second = Some(Objective {
        metric: "drag_increase_pct".into(),
        goal: Goal::Minimize,
    });
    let d = design(vehicle, &spec).map_err(|e| e.to_string())?;
    let value = |p: &dorsal_core::studies::design::DesignPoint, k: &str| p.metrics.get(k).copied().flatten();
    let points = d
        .front
        .iter()
        .filter_map(|p| {
            Some(FrontPoint {
                x_m: p.variables["dorsal_x"],
                angle_deg: p.variables["dorsal_angle"],
                radius_m: value(p, "radius_m")?,
                drag_increase_pct: value(p, "drag_increase_pct")?,
            })
        })
        .collect();
    Ok(DesignFront {
        rudder_deg,
        points,
        bare_radius_m: d.bare.get("radius_m").copied().flatten().unwrap_or(f64::NAN),
        runs: d.runs,
    })
}

/// The front's design nearest to (`drag_increase_pct`, `radius_m`) on the window's plot, in units of each axis's
/// span (so a click picks what it looks nearest to).
pub fn nearest(front: &DesignFront, drag_increase_pct: f64, radius_m: f64) -> Option<FrontPoint> {
    let span = |f: fn(&FrontPoint) -> f64| {
        let (lo, hi) = front
            .points
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        (hi - lo).max(1e-9)
    };
    let (sd, sr) = (span(|p| p.drag_increase_pct), span(|p| p.radius_m));
    front.points.iter().copied().min_by(|a, b| {
        let d = |p: &FrontPoint| {
            ((p.drag_increase_pct - drag_increase_pct) / sd).powi(2) + ((p.radius_m - radius_m) / sr).powi(2)
        };
        d(a).total_cmp(&d(b))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lab_front_is_sorted_and_a_click_picks_its_nearest_design() {
        let front = design_front(&Vehicle::default_remus(), 15.0).unwrap();
        assert!(front.runs <= LAB_BUDGET && front.points.len() >= 5, "{front:?}");
        for pair in front.points.windows(2) {
            assert!(pair[0].radius_m <= pair[1].radius_m);
        }
        let last = *front.points.last().unwrap();
        assert_eq!(nearest(&front, last.drag_increase_pct, last.radius_m), Some(last));
        assert!(front.points.iter().all(|p| p.radius_m < front.bare_radius_m + 0.1));
    }
}
