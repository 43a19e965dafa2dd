//! The free-body diagram: every force family's horizontal force at its point of application and its yaw moment,
//! in plan view (as the thesis's Figs. 16–21), laid out in panel pixels. Pure geometry; the UI paints it.
//!
//! Plan view from above: body x (forward) to the right of the panel, body y (starboard) down it, so that z (down)
//! points into the screen and a positive yaw moment N (bow to starboard) turns clockwise on the screen.

use dorsal_core::model::forces::{Family, ForceBreakdown};
use dorsal_core::model::motion::Model;
use dorsal_outputs::style::application_point;

/// One family's part of the horizontal force balance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanForce {
    /// The family.
    pub family: Family,
    /// Point of application (body x, y; m).
    pub origin_m: [f64; 2],
    /// Force (body X, Y; N).
    pub force_n: [f64; 2],
    /// Yaw moment about the CG (N·m, + bow to starboard).
    pub yaw_moment_n_m: f64,
}

/// The horizontal part of every visible family's wrench (families listed in the order of [`Family::ALL`]; the
/// ventral fin's where the vehicle has one).
pub fn plan_forces(model: &Model, forces: &ForceBreakdown, visible: &[bool; Family::COUNT]) -> Vec<PlanForce> {
    Family::ALL
        .iter()
        .zip(visible)
        .filter(|(&family, &shown)| shown && forces.has(family))
        .map(|(&family, _)| {
            let w = forces.get(family);
            let p = application_point(model, family, &w);
            PlanForce {
                family,
                origin_m: [p[0], p[1]],
                force_n: [w[0], w[1]],
                yaw_moment_n_m: w[5],
            }
        })
        .collect()
}

/// How the diagram maps metres and newtons to panel pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanLayout {
    /// Panel pixel of the body origin (the CG's station).
    pub origin_px: [f32; 2],
    /// Pixels per metre of hull.
    pub px_per_m: f32,
    /// Pixels per newton of force (one scale for every arrow: lengths compare).
    pub px_per_n: f32,
    /// Radians of arc per N·m of yaw moment (one scale for every arc).
    pub rad_per_n_m: f32,
}

/// Largest arc drawn for a yaw moment (rad).
pub const MAX_ARC_RAD: f32 = 1.5 * std::f32::consts::PI;

impl PlanLayout {
    /// Fits the hull (`aft_m` … `fore_m`) into 70 % of the panel `rect` ([x, y, width, height], px) and scales the
    /// largest force to a quarter of the panel's width and the largest moment to [`MAX_ARC_RAD`].
    pub fn fit(aft_m: f64, fore_m: f64, forces: &[PlanForce], rect: [f32; 4]) -> Self {
        let [x, y, w, h] = rect;
        let px_per_m = 0.7 * w / (fore_m - aft_m) as f32;
        let mid_m = 0.5 * (aft_m + fore_m) as f32;
        let largest_force = forces
            .iter()
            .map(|f| f.force_n[0].hypot(f.force_n[1]))
            .fold(0.0, f64::max);
        let largest_moment = forces.iter().map(|f| f.yaw_moment_n_m.abs()).fold(0.0, f64::max);
        Self {
            origin_px: [x + 0.5 * w - mid_m * px_per_m, y + 0.5 * h],
            px_per_m,
            px_per_n: if largest_force > 0.0 {
                0.25 * w / largest_force as f32
            } else {
                0.0
            },
            rad_per_n_m: if largest_moment > 0.0 {
                MAX_ARC_RAD / largest_moment as f32
            } else {
                0.0
            },
        }
    }

    /// [`Self::fit`] for `model`'s hull, from its tail to its nose.
    pub fn for_model(model: &Model, forces: &[PlanForce], rect: [f32; 4]) -> Self {
        let stations = &model.vehicle.stations;
        Self::fit(stations.tail_end_x_m, stations.nose_tip_x_m, forces, rect)
    }

    /// The panel pixel of a body point (x, y; m).
    pub fn point_px(&self, p: [f64; 2]) -> [f32; 2] {
        [
            self.origin_px[0] + p[0] as f32 * self.px_per_m,
            self.origin_px[1] + p[1] as f32 * self.px_per_m,
        ]
    }

    /// An arrow's tail and head (panel px).
    pub fn arrow_px(&self, f: &PlanForce) -> ([f32; 2], [f32; 2]) {
        let tail = self.point_px(f.origin_m);
        let head = [
            tail[0] + f.force_n[0] as f32 * self.px_per_n,
            tail[1] + f.force_n[1] as f32 * self.px_per_n,
        ];
        (tail, head)
    }

    /// A yaw moment's arc: its signed sweep (rad; + clockwise on the screen, bow to starboard).
    pub fn arc_rad(&self, f: &PlanForce) -> f32 {
        f.yaw_moment_n_m as f32 * self.rad_per_n_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dorsal_core::model::motion::State;
    use dorsal_core::model::vehicle::Vehicle;

    #[test]
    fn arrows_point_along_their_forces_with_one_scale() {
        let model = Model::new(&Vehicle::default_remus()).expect("the vehicle has a model");
        let mut state = State::straight(1.4);
        state.velocity_m_s.y = -0.1;
        state.rate_rad_s.z = 0.2;
        let forces = model.forces(&state, &model.controls(0.15));
        let plan = plan_forces(&model, &forces, &[true; Family::COUNT]);
        let layout = PlanLayout::fit(-0.9, 0.9, &plan, [0.0, 0.0, 400.0, 200.0]);
        let mut ratios = Vec::new();
        for f in &plan {
            let (tail, head) = layout.arrow_px(f);
            let d = [head[0] - tail[0], head[1] - tail[1]];
            let n = f.force_n[0].hypot(f.force_n[1]);
            if n < 1e-6 {
                continue;
            }
            // Same direction (x right, y down) …
            let cos = (d[0] as f64 * f.force_n[0] + d[1] as f64 * f.force_n[1]) / (n * (d[0].hypot(d[1]) as f64));
            assert!(cos > 0.9999, "{:?}: cos {cos}", f.family);
            ratios.push(d[0].hypot(d[1]) as f64 / n);
        }
        // … and one scale: lengths compare as the forces do.
        assert!(ratios.len() >= 5);
        assert!(ratios.iter().all(|r| (r / ratios[0] - 1.0).abs() < 1e-4), "{ratios:?}");
        let rudder = plan.iter().find(|f| f.family == Family::Rudder).unwrap();
        assert!(
            layout.point_px(rudder.origin_m)[0] < layout.origin_px[0],
            "the rudder is aft, left of the CG"
        );
        assert_eq!(layout.arc_rad(rudder).signum() as f64, rudder.yaw_moment_n_m.signum());
    }
}
