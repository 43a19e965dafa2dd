//! One output sample of a run: the time, the state, the controls asked for and those the surfaces have, the fin's
//! erected fraction and the autopilots' setpoints.

use nalgebra::Vector3;

use crate::model::forces::Controls;
use crate::model::motion::State;

/// Autopilot setpoints in force (None: that autopilot is off).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Setpoints {
    /// Heading setpoint (rad).
    pub heading_rad: Option<f64>,
    /// Yaw-rate setpoint (rad/s).
    pub yaw_rate_rad_s: Option<f64>,
    /// Depth setpoint (m).
    pub depth_m: Option<f64>,
    /// Pitch setpoint, given or commanded by the depth loop (rad).
    pub pitch_rad: Option<f64>,
}

/// The memory one output sample holds (bytes), for the run's memory bound ([`super::limits::MAX_RUN_BYTES`]).
pub const SAMPLE_BYTES: usize = std::mem::size_of::<RunSample>();

/// One output sample of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSample {
    /// Simulation time (s).
    pub time_s: f64,
    /// The full state (3-DOF runs have the out-of-plane states at zero).
    pub state: State,
    /// Control angles asked for (by the program or an autopilot, saturated) (rad).
    pub commanded: Controls,
    /// Control angles the surfaces have (after their rate limits) (rad).
    pub actual: Controls,
    /// Erected fraction of the dorsal fin's span (0 retracted, 1 erected).
    pub fin_fraction: f64,
    /// Autopilot setpoints.
    pub setpoints: Setpoints,
}

impl RunSample {
    /// The velocity over ground in NED (m/s): the body velocity through the water turned to the world
    /// (`world_from_body`, Fossen 2011 eq. 2.18), plus the water's velocity `water_ned_m_s` at the vehicle.
    pub fn track_ned_m_s(&self, water_ned_m_s: Vector3<f64>) -> Vector3<f64> {
        self.state.kinematics().attitude.world_from_body() * self.state.velocity_m_s + water_ned_m_s
    }
}
