//! What the lab's maneuver picker offers: free run and the standard maneuvers with their parameters, each turned
//! into the engine's [`Maneuver`] by the same builders the CLI subcommands use (never a second copy of them).

use serde::{Deserialize, Serialize};

use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::maneuvers::depth_change::DepthChangeSpec;
use crate::maneuvers::pullout::PulloutSpec;
use crate::maneuvers::spiral::SpiralSpec;
use crate::maneuvers::turn::TurnSpec;
use crate::maneuvers::zigzag::{Plane, ZigzagSpec};
use crate::model::motion::Dof;

/// Output sample rate of the lab's runs (Hz): the trail, plots and timeline resolution.
pub const LAB_SAMPLE_RATE_HZ: f64 = 20.0;

/// How far ahead of the playhead a free run is simulated (s); it is extended as the playhead gets there.
pub const FREE_RUN_HORIZON_S: f64 = 30.0;

/// The kinds of maneuver the picker offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ManeuverKind {
    /// The user steers: rudder, heading and depth setpoints, the fin, as the run goes.
    FreeRun,
    /// A rudder step held (the thesis's turn).
    Turn,
    /// The Kempf zig-zag.
    Zigzag,
    /// Turn, release the rudder, watch the yaw rate decay.
    Pullout,
    /// Dieudonné's direct spiral.
    Spiral,
    /// A step of the depth setpoint (6-DOF).
    DepthChange,
}

impl ManeuverKind {
    /// Every kind, in the picker's order.
    pub const ALL: [ManeuverKind; 6] = [
        ManeuverKind::FreeRun,
        ManeuverKind::Turn,
        ManeuverKind::Zigzag,
        ManeuverKind::Pullout,
        ManeuverKind::Spiral,
        ManeuverKind::DepthChange,
    ];

    /// The name shown in the picker and accepted by `dorsal screenshot --maneuver`.
    pub fn key(self) -> &'static str {
        match self {
            ManeuverKind::FreeRun => "free-run",
            ManeuverKind::Turn => "turn",
            ManeuverKind::Zigzag => "zigzag",
            ManeuverKind::Pullout => "pullout",
            ManeuverKind::Spiral => "spiral",
            ManeuverKind::DepthChange => "depth-change",
        }
    }

    /// The kind named `key`, if any.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.key() == key)
    }
}

/// The picker's state: a kind and the parameters of every kind (kept when the user switches between them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ManeuverChoice {
    /// The picked kind.
    pub kind: ManeuverKind,
    /// 6-DOF (the depth autopilot on; in free run the heading autopilot too) or the 3-DOF horizontal plane.
    pub six_dof: bool,
    /// Rudder angle of the turn, zig-zag and pull-out (deg, + starboard).
    pub rudder_deg: f64,
    /// Turn: simulated time (s).
    pub turn_duration_s: f64,
    /// Zig-zag: heading change at which the rudder switches (deg).
    pub switch_deg: f64,
    /// Zig-zag: number of switches.
    pub switches: usize,
    /// Pull-out: time with the rudder over, then time after the release (s).
    pub pullout_turn_s: f64,
    /// Pull-out: time after the release (s).
    pub pullout_after_s: f64,
    /// Spiral: largest rudder angle (deg) and the step between angles (deg).
    pub spiral_max_deg: f64,
    /// Spiral: step between rudder angles (deg).
    pub spiral_step_deg: f64,
    /// Spiral: time each angle is held (s).
    pub spiral_hold_s: f64,
    /// Depth change: the new depth setpoint (m).
    pub depth_to_m: f64,
    /// Depth change: simulated time (s).
    pub depth_duration_s: f64,
}

impl Default for ManeuverChoice {
    fn default() -> Self {
        Self {
            kind: ManeuverKind::FreeRun,
            six_dof: false,
            rudder_deg: 10.0,
            turn_duration_s: 65.0,
            switch_deg: 10.0,
            switches: 4,
            pullout_turn_s: 60.0,
            pullout_after_s: 60.0,
            spiral_max_deg: 20.0,
            spiral_step_deg: 5.0,
            spiral_hold_s: 40.0,
            depth_to_m: 20.0,
            depth_duration_s: 120.0,
        }
    }
}

impl ManeuverChoice {
    /// Degrees of freedom (a depth change is always 6-DOF).
    pub fn dof(&self) -> Dof {
        if self.six_dof || self.kind == ManeuverKind::DepthChange {
            Dof::Six
        } else {
            Dof::Three
        }
    }

    /// The engine's maneuver for this choice, on `vehicle`, sampled at [`LAB_SAMPLE_RATE_HZ`].
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        match self.kind {
            ManeuverKind::FreeRun => free_run(vehicle, self.dof(), self.rudder_deg),
            ManeuverKind::Turn => self.turn_spec().maneuver(vehicle),
            ManeuverKind::Zigzag => self.zigzag_spec().maneuver(vehicle),
            ManeuverKind::Pullout => self.pullout_spec().maneuver(vehicle),
            ManeuverKind::Spiral => self.spiral_spec().direct(vehicle),
            ManeuverKind::DepthChange => self.depth_change_spec().maneuver(vehicle),
        }
    }

    /// The turn's specification.
    pub fn turn_spec(&self) -> TurnSpec {
        TurnSpec {
            rudder_deg: self.rudder_deg,
            dof: self.dof(),
            duration_s: self.turn_duration_s,
            sample_interval_s: 1.0 / LAB_SAMPLE_RATE_HZ,
            ..Default::default()
        }
    }

    /// The zig-zag's specification (horizontal, ended at the check after the last switch).
    pub fn zigzag_spec(&self) -> ZigzagSpec {
        ZigzagSpec {
            rudder_deg: self.rudder_deg,
            switch_deg: self.switch_deg,
            plane: Plane::Horizontal,
            switches: self.switches,
            dof: self.dof(),
            duration_s: None,
            sample_rate_hz: LAB_SAMPLE_RATE_HZ,
        }
    }

    /// The pull-out's specification.
    pub fn pullout_spec(&self) -> PulloutSpec {
        PulloutSpec {
            rudder_deg: self.rudder_deg,
            turn_duration_s: self.pullout_turn_s,
            after_s: self.pullout_after_s,
            dof: self.dof(),
            sample_rate_hz: LAB_SAMPLE_RATE_HZ,
        }
    }

    /// The direct spiral's specification.
    pub fn spiral_spec(&self) -> SpiralSpec {
        SpiralSpec {
            rudder_deg: spiral_angles(self.spiral_max_deg, self.spiral_step_deg),
            reverse: false,
            hold_s: self.spiral_hold_s,
            dof: self.dof(),
            sample_rate_hz: LAB_SAMPLE_RATE_HZ,
        }
    }

    /// The depth change's specification (from the vehicle file's default depth).
    pub fn depth_change_spec(&self) -> DepthChangeSpec {
        DepthChangeSpec {
            from_m: None,
            to_m: self.depth_to_m,
            duration_s: self.depth_duration_s,
            sample_rate_hz: LAB_SAMPLE_RATE_HZ,
        }
    }
}

/// The spiral's rudder angles: from +max down to −max in `step` (both ends included).
pub fn spiral_angles(max_deg: f64, step_deg: f64) -> Vec<f64> {
    let (max, step) = (max_deg.abs().max(step_deg.abs()), step_deg.abs().max(0.5));
    let n = (2.0 * max / step).round() as usize;
    (0..=n).map(|i| max - i as f64 * step).collect()
}

/// A free run: the rudder at `rudder_deg` from t = 0 (in 6-DOF the heading and depth autopilots hold the start
/// until the user moves the rudder), simulated [`FREE_RUN_HORIZON_S`] ahead; the lab appends the user's commands.
pub fn free_run(vehicle: VehicleChoice, dof: Dof, rudder_deg: f64) -> Maneuver {
    let steps = match dof {
        Dof::Three => vec![Step {
            label: Some("rudder".into()),
            when: Trigger::TimeS(0.0),
            rudder_deg: Some(rudder_deg),
            ..Default::default()
        }],
        Dof::Six => Vec::new(),
    };
    let mut m = Maneuver::new(
        "free run".into(),
        vehicle,
        dof,
        FREE_RUN_HORIZON_S,
        LAB_SAMPLE_RATE_HZ,
        steps,
    );
    m.autopilot.heading_hold = Some(dof == Dof::Six);
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spiral_angles_run_from_plus_to_minus_max() {
        assert_eq!(spiral_angles(10.0, 5.0), vec![10.0, 5.0, 0.0, -5.0, -10.0]);
    }

    #[test]
    fn kinds_round_trip_through_their_keys() {
        for k in ManeuverKind::ALL {
            assert_eq!(ManeuverKind::from_key(k.key()), Some(k));
        }
        assert_eq!(ManeuverKind::from_key("barrel-roll"), None);
    }
}
