//! Depth keeping in waves (docs/waves.md): the straight run held at a depth by the depth and heading autopilots in a
//! sea, and its RMS depth and pitch errors once the start's transient has gone, at each of several depths. Linear in
//! the wave, the errors fall with depth as the orbital flow does, e^(−kz).

use rayon::prelude::*;

use crate::engine::program::{Maneuver, VehicleChoice};
use crate::engine::RunError;
use crate::model::motion::Dof;
use crate::simulator::Simulator;
use crate::waves::SeaState;

/// How long each run lasts and from when its errors count (s): a minute of settling, then 80 s (ten encounter
/// periods of an 8 s head sea).
pub const DURATION_S: f64 = 140.0;
/// From when the errors count (s).
pub const SETTLED_S: f64 = 60.0;

/// The errors at one depth.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DepthKeepingErrors {
    /// The depth held (m).
    pub depth_m: f64,
    /// RMS of z − z_d over the settled part (m).
    pub depth_rms_m: f64,
    /// RMS of the pitch θ over the settled part (deg).
    pub pitch_rms_deg: f64,
}

/// Depth keeping at each of `depths_m` in `waves` (6-DOF, heading north, 10 Hz samples), the runs on threads.
pub fn depth_keeping_in_waves(
    simulator: &Simulator,
    waves: &SeaState,
    depths_m: &[f64],
) -> Result<Vec<DepthKeepingErrors>, RunError> {
    depths_m
        .par_iter()
        .map(|&depth_m| {
            let mut maneuver = Maneuver::new(
                format!("depth keeping at {depth_m} m in waves"),
                VehicleChoice::default(),
                Dof::Six,
                DURATION_S,
                10.0,
                Vec::new(),
            );
            maneuver.initial.depth_m = Some(depth_m);
            maneuver.waves = Some(waves.clone());
            let run = simulator.run(&maneuver)?;
            let settled: Vec<_> = run.samples().iter().filter(|s| s.time_s >= SETTLED_S).collect();
            let rms = |f: &dyn Fn(&crate::engine::RunSample) -> f64| {
                (settled.iter().map(|s| f(s).powi(2)).sum::<f64>() / settled.len() as f64).sqrt()
            };
            Ok(DepthKeepingErrors {
                depth_m,
                depth_rms_m: rms(&|s| s.state.position_m.z - depth_m),
                pitch_rms_deg: rms(&|s| s.state.attitude_rad.y.to_degrees()),
            })
        })
        .collect()
}
