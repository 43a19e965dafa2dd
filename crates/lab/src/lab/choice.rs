//! What the lab's maneuver picker offers: free run and the catalogue's standard maneuvers with their parameters,
//! each turned into the engine's [`Maneuver`] by the catalogue, as the CLI subcommands are (never a second list).

use dorsal_core::engine::program::RudderCommand;
use serde::{Deserialize, Serialize};

use dorsal_core::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use dorsal_core::maneuvers::spiral::{spiral_angles, SpiralSpec};
use dorsal_core::maneuvers::Standard;
use dorsal_core::model::motion::Dof;

/// Output sample rate of the lab's runs (Hz): the trail, plots and timeline resolution.
pub const LAB_SAMPLE_RATE_HZ: f64 = 20.0;

/// How far ahead of the playhead a free run is simulated (s); it is extended as the playhead gets there (the run
/// goes on from its last step, so an extension costs only the new stretch).
pub const FREE_RUN_HORIZON_S: f64 = 10.0;

/// What the picker has picked: the free run, or a standard maneuver of the catalogue (by its key).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManeuverKind {
    /// The user steers: rudder, heading and depth setpoints, the fin, as the run goes.
    FreeRun,
    /// A standard maneuver ([`Standard::KEYS`]).
    Standard(&'static str),
}

impl ManeuverKind {
    /// Every kind, in the picker's order: the free run, then the catalogue's.
    pub fn all() -> Vec<ManeuverKind> {
        std::iter::once(ManeuverKind::FreeRun)
            .chain(Standard::KEYS.iter().map(|k| ManeuverKind::Standard(k)))
            .collect()
    }

    /// The name shown in the picker and accepted by `dorsal screenshot --maneuver`.
    pub fn key(self) -> &'static str {
        match self {
            ManeuverKind::FreeRun => "free-run",
            ManeuverKind::Standard(key) => key,
        }
    }

    /// The kind named `key`, if any.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::all().into_iter().find(|k| k.key() == key)
    }
}

/// A [`ManeuverKind`] in settings files: its key.
mod kind_key {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::ManeuverKind;

    pub fn serialize<S: Serializer>(kind: &ManeuverKind, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(kind.key())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<ManeuverKind, D::Error> {
        let key = String::deserialize(deserializer)?;
        ManeuverKind::from_key(&key).ok_or_else(|| serde::de::Error::custom(format!("unknown maneuver `{key}`")))
    }
}

/// The picker's state: a kind and the parameters of every standard maneuver (kept when the user switches between
/// them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ManeuverChoice {
    /// The picked kind.
    #[serde(with = "kind_key")]
    pub kind: ManeuverKind,
    /// 6-DOF (the depth autopilot on; in free run the heading autopilot too) or the 3-DOF horizontal plane.
    pub six_dof: bool,
    /// The free run's rudder angle at t = 0 (deg, + starboard).
    pub rudder_deg: f64,
    /// Every standard maneuver's parameters, in the catalogue's order.
    pub standards: Vec<Standard>,
}

impl Default for ManeuverChoice {
    fn default() -> Self {
        let standards = Standard::KEYS
            .iter()
            .map(|key| match Standard::default_of(key).expect("a catalogue key") {
                // A spiral the lab plays in a few minutes: ±20° in 5° steps, held 40 s each.
                Standard::Spiral(spiral) => Standard::Spiral(SpiralSpec {
                    rudder_deg: spiral_angles(20.0, 5.0),
                    hold_s: 40.0,
                    ..spiral
                }),
                other => other,
            })
            .collect();
        Self {
            kind: ManeuverKind::FreeRun,
            six_dof: false,
            rudder_deg: 10.0,
            standards,
        }
    }
}

impl ManeuverChoice {
    /// The choice of `kind` with the lab's default parameters.
    pub fn of(kind: ManeuverKind) -> Self {
        Self {
            kind,
            ..Self::default()
        }
    }

    /// Degrees of freedom (a depth change is always 6-DOF).
    pub fn dof(&self) -> Dof {
        if self.six_dof || matches!(self.standard(), Some(Standard::DepthChange(_))) {
            Dof::Six
        } else {
            Dof::Three
        }
    }

    /// The picked standard maneuver's parameters (None for the free run).
    pub fn standard(&self) -> Option<&Standard> {
        let ManeuverKind::Standard(key) = self.kind else {
            return None;
        };
        self.standards.iter().find(|s| s.key() == key)
    }

    /// The picked standard maneuver's parameters, to edit.
    pub fn standard_mut(&mut self) -> Option<&mut Standard> {
        let ManeuverKind::Standard(key) = self.kind else {
            return None;
        };
        self.standards.iter_mut().find(|s| s.key() == key)
    }

    /// Picks `standard` with these parameters.
    pub fn set(&mut self, standard: Standard) {
        self.kind = ManeuverKind::Standard(standard.key());
        match self.standard_mut() {
            Some(s) => *s = standard,
            None => self.standards.push(standard),
        }
    }

    /// The engine's maneuver for this choice, on `vehicle`, sampled at [`LAB_SAMPLE_RATE_HZ`].
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        match self.standard() {
            None => free_run(vehicle, self.dof(), self.rudder_deg),
            Some(standard) => {
                let mut m = standard.maneuver(vehicle);
                m.dof = self.dof();
                m.sample_rate_hz = LAB_SAMPLE_RATE_HZ;
                m
            }
        }
    }
}

/// A free run: the rudder at `rudder_deg` from t = 0 (in 6-DOF the heading and depth autopilots hold the start
/// until the user moves the rudder), simulated [`FREE_RUN_HORIZON_S`] ahead; the lab appends the user's commands.
pub fn free_run(vehicle: VehicleChoice, dof: Dof, rudder_deg: f64) -> Maneuver {
    let steps = match dof {
        Dof::Three => vec![Step {
            label: Some("rudder".into()),
            when: Trigger::TimeS(0.0),
            rudder: Some(RudderCommand::AngleDeg(rudder_deg)),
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
        for k in ManeuverKind::all() {
            assert_eq!(ManeuverKind::from_key(k.key()), Some(k));
        }
        assert_eq!(ManeuverKind::from_key("barrel-roll"), None);
    }
}
