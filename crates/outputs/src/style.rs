//! Presentation constants shared by the recordings, the report and the viewer: one colour per force family and the
//! force-arrow length scale.

use dorsal_core::model::forces::{Family, Wrench};
use dorsal_core::model::motion::Model;

/// Force arrows are drawn 1 m long per this many newtons (10 N per m: the vehicle is 1.33 m long and the steady-turn
/// forces are a few newtons).
pub const FORCE_ARROW_N_PER_M: f64 = 10.0;

/// A fixed sRGB colour per force family.
pub fn family_color(family: Family) -> [u8; 3] {
    match family {
        Family::Gyroscopic => [230, 159, 0],
        Family::AddedMass => [86, 180, 233],
        Family::BodyLift => [0, 158, 115],
        Family::AxialDrag => [150, 150, 150],
        Family::CrossflowDrag => [240, 228, 66],
        Family::Rudder => [213, 94, 0],
        Family::SternPlanes => [204, 121, 167],
        Family::DorsalFin => [220, 30, 60],
        Family::Hydrostatics => [0, 114, 178],
        Family::Propulsion => [120, 80, 200],
        Family::VentralFin => [160, 20, 110],
        Family::FroudeKrylov => [30, 60, 160],
        Family::Diffraction => [140, 220, 250],
    }
}

/// Hull colour of the REMUS 100 (its yellow body).
pub const HULL_COLOR: [u8; 3] = [235, 200, 40];

/// Fin colour (dark grey).
pub const FIN_COLOR: [u8; 3] = [60, 60, 66];

/// Dorsal-fin colour.
pub const DORSAL_COLOR: [u8; 3] = [200, 40, 50];

/// Colour of the vehicle: its trail in the scene, its lines in the lab's plots and, in the report's figures, the
/// vehicle with its dorsal fin (sRGB).
pub const VEHICLE_COLOR: [u8; 3] = [60, 170, 255];

/// Colour of the ghost: its hull and trail in the scene, its lines in the lab's plots and, in the report's figures,
/// the bare vehicle (the ghost is the vehicle without its fin unless a scenario says otherwise; sRGB).
pub const GHOST_COLOR: [u8; 3] = [235, 150, 255];

/// Colour of a mission's planned path and its waypoints (sRGB).
pub const PATH_COLOR: [u8; 3] = [250, 240, 160];

/// Colour of the ocean current's arrows (sRGB).
pub const CURRENT_COLOR: [u8; 3] = [90, 230, 200];

/// Current arrows are drawn this many metres long per m/s of current (10 m per m/s: a 0.3 m/s current's arrow is
/// 3 m, twice the vehicle).
pub const CURRENT_ARROW_M_PER_M_S: f64 = 10.0;

/// Where each family's arrow starts, in the body frame (m): its point of application.
pub fn application_point(model: &Model, family: Family, wrench: &Wrench) -> [f64; 3] {
    let c = &model.coefficients;
    let v = &model.vehicle;
    let (aft, fwd) = (v.stations.tail_end_x_m, v.stations.nose_tip_x_m);
    let lateral_centre = || {
        if wrench[1].abs() > 1e-9 {
            (wrench[5] / wrench[1]).clamp(aft, fwd)
        } else {
            0.0
        }
    };
    let cg = c.center_of_gravity_m;
    match family {
        Family::Rudder => [c.rudder.x_m, 0.0, 0.0],
        Family::SternPlanes => [c.stern_plane.x_m, 0.0, 0.0],
        Family::DorsalFin => c.dorsal.map_or([0.0; 3], |d| [d.surface.x_m, 0.0, d.z_m]),
        Family::VentralFin => c.ventral.map_or([0.0; 3], |d| [d.surface.x_m, 0.0, d.z_m]),
        Family::BodyLift => [c.x_cp_m, 0.0, 0.0],
        Family::CrossflowDrag | Family::AddedMass => [lateral_centre(), 0.0, 0.0],
        Family::Gyroscopic | Family::Hydrostatics => [cg.x, cg.y, cg.z],
        Family::Propulsion => [aft, 0.0, 0.0],
        Family::AxialDrag => [fwd, 0.0, 0.0],
        // The waves' loads act where their moment puts their larger cross force: x = −M/Z in heave, N/Y in sway.
        Family::FroudeKrylov | Family::Diffraction => {
            if wrench[2].abs() > wrench[1].abs() && wrench[2].abs() > 1e-9 {
                [(-wrench[4] / wrench[2]).clamp(aft, fwd), 0.0, 0.0]
            } else {
                [lateral_centre(), 0.0, 0.0]
            }
        }
    }
}

/// The arrow of a family's force, scaled to [`FORCE_ARROW_N_PER_M`] (m).
pub fn arrow_vector(wrench: &Wrench) -> [f32; 3] {
    let s = FORCE_ARROW_N_PER_M;
    [(wrench[0] / s) as f32, (wrench[1] / s) as f32, (wrench[2] / s) as f32]
}
