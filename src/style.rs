//! Presentation constants shared by the recordings, the report and the viewer: one colour per force family and the
//! force-arrow length scale.

use crate::model::forces::Family;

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
    }
}

/// Hull colour of the REMUS 100 (its yellow body).
pub const HULL_COLOR: [u8; 3] = [235, 200, 40];

/// Fin colour (dark grey).
pub const FIN_COLOR: [u8; 3] = [60, 60, 66];

/// Dorsal-fin colour.
pub const DORSAL_COLOR: [u8; 3] = [200, 40, 50];
