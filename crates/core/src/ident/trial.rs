//! The input designer: a free-running trial that excites the dynamics to identify, as a maneuver file. The
//! 3-2-1-1 multistep of flight testing (steps of 3, 2, 1 and 1 units Δt of alternating sign: a wide band from a
//! short record; Koehler 1977, Jategaonkar 2015 §2.5), a maximal-length pseudo-random binary sequence (PRBS), or a
//! zig-zag (which excites the nonlinear range). The rudder (or the stern planes) moves about its trim angle of the
//! straight run; after a multistep it returns to trim and the response decays.

use crate::analysis::trim::{straight_run, TrimError};
use crate::engine::program::{Maneuver, PlaneCommand, RudderCommand, Step, Trigger, VehicleChoice};
use crate::maneuvers::zigzag::{Plane, ZigzagSpec};
use crate::model::motion::{Dof, Model};

/// Longest trial (s).
pub const MAX_DURATION_S: f64 = 3600.0;

/// The trial's input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrialInput {
    /// The 3-2-1-1 multistep: +A for 3Δt, −A for 2Δt, +A for Δt, −A for Δt, then trim.
    ThreeTwoOneOne,
    /// A maximal-length PRBS of ±A, one bit per Δt, to the end of the trial.
    Prbs,
    /// A zig-zag ±A switching at a heading change (pitch) of ±ψs.
    Zigzag,
}

impl TrialInput {
    /// Every input.
    pub const ALL: [TrialInput; 3] = [TrialInput::ThreeTwoOneOne, TrialInput::Prbs, TrialInput::Zigzag];

    /// Its key (`--input`).
    pub fn key(self) -> &'static str {
        match self {
            TrialInput::ThreeTwoOneOne => "3211",
            TrialInput::Prbs => "prbs",
            TrialInput::Zigzag => "zigzag",
        }
    }

    /// The input for a key.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|i| i.key() == key)
    }

    /// What it is.
    pub fn description(self) -> &'static str {
        match self {
            TrialInput::ThreeTwoOneOne => "the 3-2-1-1 multistep: ±A for 3, 2, 1, 1 units of Δt, then trim",
            TrialInput::Prbs => "a maximal-length pseudo-random binary sequence of ±A, one bit per Δt",
            TrialInput::Zigzag => "a zig-zag ±A switching at ±ψs of heading (pitch)",
        }
    }
}

/// A trial to design.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSpec {
    /// The input.
    pub input: TrialInput,
    /// The plane: the rudder (horizontal) or the stern planes (vertical, 6-DOF).
    pub plane: Plane,
    /// The input's amplitude about trim (deg).
    pub amplitude_deg: f64,
    /// The unit Δt of the multistep, the PRBS's bit (s).
    pub step_s: f64,
    /// When the input starts (s).
    pub start_s: f64,
    /// The trial's duration (s).
    pub duration_s: f64,
    /// The record's sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Degrees of freedom (the vertical plane needs 6).
    pub dof: Dof,
    /// The PRBS's register length (bits, 5–10: a period of 2ⁿ − 1 bits).
    pub prbs_bits: u32,
    /// The zig-zag's switching angle ψs (deg); default the amplitude.
    pub switch_deg: Option<f64>,
}

impl TrialSpec {
    /// The defaults of an input in a plane and at an amplitude: Δt 1 s from t = 5 s, 300 s at 20 Hz, 3-DOF
    /// (horizontal) or 6-DOF (vertical), a 7-bit PRBS.
    pub fn new(input: TrialInput, plane: Plane, amplitude_deg: f64) -> Self {
        Self {
            input,
            plane,
            amplitude_deg,
            step_s: 1.0,
            start_s: 5.0,
            duration_s: 300.0,
            sample_rate_hz: 20.0,
            dof: if plane == Plane::Vertical { Dof::Six } else { Dof::Three },
            prbs_bits: 7,
            switch_deg: None,
        }
    }

    /// The trial as a maneuver of the vehicle `choice` (its model `model`: the trim sets the surfaces' centre).
    pub fn maneuver(&self, model: &Model, choice: VehicleChoice, max_angle_deg: f64) -> Result<Maneuver, TrialError> {
        self.check(max_angle_deg)?;
        let trim = straight_run(model, None, self.dof)?;
        let centre_deg = match self.plane {
            Plane::Horizontal => trim.controls.rudder_rad.to_degrees(),
            Plane::Vertical => trim.controls.stern_plane_rad.to_degrees(),
        };
        if centre_deg.abs() + self.amplitude_deg > max_angle_deg {
            return Err(TrialError::Setting {
                field: "amplitude_deg",
                value: self.amplitude_deg,
                reason: format!(
                    "the trim's {centre_deg:.3}° ± the amplitude passes the surface's limit of {max_angle_deg}°"
                ),
            });
        }
        let deflect = |label: String, at_s: Option<f64>, deg: f64| -> Step {
            let angle = centre_deg + deg;
            Step {
                label: Some(label),
                when: Trigger::TimeS(at_s.unwrap_or(0.0)),
                rudder: (self.plane == Plane::Horizontal).then_some(RudderCommand::AngleDeg(angle)),
                plane: (self.plane == Plane::Vertical).then_some(PlaneCommand::AngleDeg(angle)),
                ..Default::default()
            }
        };
        let a = self.amplitude_deg;
        let steps = match self.input {
            TrialInput::ThreeTwoOneOne => {
                let mut t = self.start_s;
                let mut steps = Vec::new();
                for (units, sign) in [(3.0, 1.0), (2.0, -1.0), (1.0, 1.0), (1.0, -1.0)] {
                    steps.push(deflect(format!("{units}Δt at {}", sign * a), Some(t), sign * a));
                    t += units * self.step_s;
                }
                steps.push(deflect("back to trim".into(), Some(t), 0.0));
                steps
            }
            TrialInput::Prbs => {
                let mut steps = Vec::new();
                let mut previous = 0.0;
                for (k, bit) in prbs(self.prbs_bits).into_iter().cycle().enumerate() {
                    let t = self.start_s + k as f64 * self.step_s;
                    if t >= self.duration_s {
                        break;
                    }
                    let value = if bit { a } else { -a };
                    if value != previous {
                        steps.push(deflect(format!("bit {k}"), Some(t), value));
                        previous = value;
                    }
                }
                steps
            }
            TrialInput::Zigzag => {
                let zigzag = ZigzagSpec {
                    rudder_deg: a,
                    switch_deg: self.switch_deg.unwrap_or(a),
                    plane: self.plane,
                    switches: 400,
                    dof: self.dof,
                    duration_s: Some(self.duration_s),
                    sample_rate_hz: self.sample_rate_hz,
                };
                let mut steps = zigzag.maneuver(choice.clone()).steps;
                for (i, step) in steps.iter_mut().enumerate() {
                    if i == 0 {
                        step.when = Trigger::TimeS(self.start_s);
                    }
                    if let Some(RudderCommand::AngleDeg(d)) = step.rudder.as_mut() {
                        *d += centre_deg;
                    }
                    if let Some(PlaneCommand::AngleDeg(d)) = step.plane.as_mut() {
                        *d += centre_deg;
                    }
                }
                steps
            }
        };
        let name = format!(
            "trial: {} ±{a}° ({}, Δt {} s)",
            self.input.key(),
            if self.plane == Plane::Horizontal {
                "rudder"
            } else {
                "stern planes"
            },
            self.step_s
        );
        Ok(Maneuver::new(
            name,
            choice,
            self.dof,
            self.duration_s,
            self.sample_rate_hz,
            steps,
        ))
    }

    /// Checks the settings (`max_angle_deg`: the surface's limit).
    fn check(&self, max_angle_deg: f64) -> Result<(), TrialError> {
        let bad = |field: &'static str, value: f64, reason: String| Err(TrialError::Setting { field, value, reason });
        if !(self.amplitude_deg.is_finite() && self.amplitude_deg > 0.0 && self.amplitude_deg <= max_angle_deg) {
            return bad("amplitude_deg", self.amplitude_deg, format!("in (0, {max_angle_deg}]°"));
        }
        if !(self.step_s.is_finite() && (0.05..=120.0).contains(&self.step_s)) {
            return bad("step_s", self.step_s, "in [0.05, 120] s".into());
        }
        if !(self.duration_s.is_finite() && self.duration_s > 0.0 && self.duration_s <= MAX_DURATION_S) {
            return bad("duration_s", self.duration_s, format!("in (0, {MAX_DURATION_S}] s"));
        }
        if !(self.start_s.is_finite() && self.start_s >= 0.0) {
            return bad("start_s", self.start_s, "at least 0 s".into());
        }
        let end = match self.input {
            TrialInput::ThreeTwoOneOne => self.start_s + 7.0 * self.step_s,
            _ => self.start_s,
        };
        if end >= self.duration_s {
            return bad(
                "duration_s",
                self.duration_s,
                format!("the input runs to {end} s: the trial must outlast it"),
            );
        }
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz > 0.0 && self.sample_rate_hz <= 1000.0) {
            return bad("sample_rate_hz", self.sample_rate_hz, "in (0, 1000] Hz".into());
        }
        if !(5..=10).contains(&self.prbs_bits) {
            return bad("prbs_bits", self.prbs_bits as f64, "5 to 10".into());
        }
        if let Some(s) = self.switch_deg {
            if !(s.is_finite() && s > 0.0 && s < 180.0) {
                return bad("switch_deg", s, "in (0, 180)°".into());
            }
        }
        if self.plane == Plane::Vertical && self.dof == Dof::Three {
            return bad("dof", 3.0, "the vertical plane needs 6 DOF".into());
        }
        Ok(())
    }
}

/// One period (2ⁿ − 1 bits) of the maximal-length sequence of an n-bit Fibonacci shift register (taps of
/// Xilinx XAPP052's table), from all ones.
pub fn prbs(bits: u32) -> Vec<bool> {
    let taps: &[u32] = match bits {
        5 => &[5, 3],
        6 => &[6, 5],
        7 => &[7, 6],
        8 => &[8, 6, 5, 4],
        9 => &[9, 5],
        _ => &[10, 7],
    };
    let mut register: u32 = (1 << bits) - 1;
    (0..(1u32 << bits) - 1)
        .map(|_| {
            let feedback = taps.iter().fold(0, |acc, t| acc ^ ((register >> (t - 1)) & 1));
            register = ((register << 1) | feedback) & ((1 << bits) - 1);
            feedback == 1
        })
        .collect()
}

/// Why a trial cannot be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrialError {
    /// A setting is out of range.
    #[error("{field} {value}: {reason}")]
    Setting {
        /// The setting (`TrialSpec`'s field).
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        reason: String,
    },
    /// The straight run has no trim.
    #[error(transparent)]
    Trim(#[from] TrimError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_prbs_is_maximal_length_and_balanced() {
        for bits in 5..=10 {
            let sequence = prbs(bits);
            let ones = sequence.iter().filter(|b| **b).count();
            // A maximal-length sequence of period 2ⁿ − 1 has 2ⁿ⁻¹ ones.
            assert_eq!(sequence.len(), (1 << bits) - 1);
            assert_eq!(ones, 1 << (bits - 1), "{bits} bits");
        }
    }
}
