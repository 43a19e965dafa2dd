//! Spiral tests (reference `maneuvering-tests.md` §3; definitions in `docs/metrics.md`): Dieudonné's direct spiral
//! (the rudder stepped from the first angle to the last and back, each held until the yaw rate is steady) and
//! Bech's reverse spiral (a yaw-rate autopilot holds each commanded yaw rate; the mean rudder it needs is recorded).

use crate::engine::program::RudderCommand;
use serde::{Deserialize, Serialize};

use super::error::ParameterError;
use super::keywords::{Keywords, RunOptions};
use super::parameter::{Parameter, ParameterKind};
use super::standard::{
    with_settings_of, LabControls, LabelledRun, MetricRow, Slider, StandardManeuver, Studied, Swept,
};
use super::summary::{live_value, Summary};
use super::turn::check_rudder;
use crate::engine::limits::MAX_DURATION_S;
use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::{RunError, RunResult};
use crate::model::motion::Dof;
use crate::model::vehicle::{exact_number, short_number, Vehicle};
use crate::simulator::{Run, Simulator};

/// The shortest hold of one angle (s): each angle's steady yaw rate is the mean over its hold's last tenth.
pub const MIN_HOLD_S: f64 = 1.0;

/// A spiral to run. In a maneuver file's `[standard]` table: `rudder_deg` (a list), `hold_s`, `reverse`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpiralSpec {
    /// Rudder angles of the first branch, in order (deg); the second branch runs them back.
    pub rudder_deg: Vec<f64>,
    /// How long each angle (or yaw rate) is held (s).
    pub hold_s: f64,
    /// Also run Bech's reverse spiral over the yaw rates the direct spiral reached.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub reverse: bool,
    /// Degrees of freedom.
    #[serde(skip)]
    pub dof: Dof,
    /// Output sample rate (Hz); the metrics do not depend on it.
    #[serde(skip)]
    pub sample_rate_hz: f64,
}

impl Default for SpiralSpec {
    /// `dorsal spiral`'s defaults: 25° to −25° in 2.5° steps, held 60 s each.
    fn default() -> Self {
        Self {
            rudder_deg: (0..=20).map(|i| 25.0 - 2.5 * f64::from(i)).collect(),
            hold_s: 60.0,
            reverse: false,
            dof: Dof::Three,
            sample_rate_hz: 50.0,
        }
    }
}

/// Most rudder angles a spiral's branch may hold.
pub const MAX_SPIRAL_ANGLES: usize = 1000;

/// One point of a spiral curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpiralPoint {
    /// Rudder angle (deg): held (direct) or the mean needed (reverse).
    pub rudder_deg: f64,
    /// Steady yaw rate (deg/s): reached (direct) or held (reverse).
    pub yaw_rate_deg_s: f64,
    /// `down` and `up` for the direct spiral's branches, `reverse` for Bech's.
    pub branch: &'static str,
}

impl SpiralSpec {
    /// The direct spiral's rudder sequence: the first branch, then back without repeating its last angle.
    pub fn sequence(&self) -> Vec<(f64, &'static str)> {
        let mut out: Vec<(f64, &'static str)> = self.rudder_deg.iter().map(|&d| (d, "down")).collect();
        out.extend(self.rudder_deg.iter().rev().skip(1).map(|&d| (d, "up")));
        out
    }

    fn held(&self, name: String, vehicle: VehicleChoice, steps: Vec<Step>) -> Maneuver {
        let duration_s = self.hold_s * steps.len() as f64;
        Maneuver::new(name, vehicle, self.dof, duration_s, self.sample_rate_hz, steps)
    }

    /// The direct spiral as a maneuver file: one step per rudder angle, each held for `hold_s`.
    pub fn direct(&self, vehicle: VehicleChoice) -> Maneuver {
        let steps = self
            .sequence()
            .into_iter()
            .enumerate()
            .map(|(i, (rudder, branch))| Step {
                label: Some(format!("{branch} {rudder:+}°")),
                when: Trigger::TimeS(i as f64 * self.hold_s),
                rudder: Some(RudderCommand::AngleDeg(rudder)),
                ..Default::default()
            })
            .collect();
        self.held("direct spiral".into(), vehicle, steps)
    }

    /// Bech's reverse spiral: the yaw-rate autopilot holds each of `yaw_rates_deg_s` for `hold_s`.
    pub fn reverse(&self, vehicle: VehicleChoice, yaw_rates_deg_s: &[f64]) -> Maneuver {
        let steps = yaw_rates_deg_s
            .iter()
            .enumerate()
            .map(|(i, &rate)| Step {
                label: Some(format!("hold {rate:+.3} deg/s")),
                when: Trigger::TimeS(i as f64 * self.hold_s),
                rudder: Some(RudderCommand::YawRateDegS(rate)),
                ..Default::default()
            })
            .collect();
        self.held("reverse spiral".into(), vehicle, steps)
    }

    /// The direct spiral's points: the mean yaw rate over the last 10 % of each hold (dense output).
    pub fn direct_points(&self, run: &RunResult) -> Vec<SpiralPoint> {
        self.sequence()
            .into_iter()
            .enumerate()
            .filter_map(|(i, (rudder, branch))| {
                let end = (i + 1) as f64 * self.hold_s;
                (end <= run.end_time_s + 1e-9).then(|| SpiralPoint {
                    rudder_deg: rudder,
                    yaw_rate_deg_s: run
                        .trajectory
                        .mean(end - 0.1 * self.hold_s, end, |s| s.rate_rad_s.z)
                        .to_degrees(),
                    branch,
                })
            })
            .collect()
    }

    /// The reverse spiral's points: the mean rudder over the samples of the last 10 % of each hold.
    pub fn reverse_points(&self, run: &RunResult, yaw_rates_deg_s: &[f64]) -> Vec<SpiralPoint> {
        yaw_rates_deg_s
            .iter()
            .enumerate()
            .map(|(i, &rate)| {
                let end = (i + 1) as f64 * self.hold_s;
                let start = end - 0.1 * self.hold_s;
                let held: Vec<f64> = run
                    .samples
                    .iter()
                    .filter(|s| s.time_s >= start && s.time_s <= end)
                    .map(|s| s.actual.rudder_rad.to_degrees())
                    .collect();
                SpiralPoint {
                    rudder_deg: held.iter().sum::<f64>() / held.len().max(1) as f64,
                    yaw_rate_deg_s: rate,
                    branch: "reverse",
                }
            })
            .collect()
    }
}

impl SpiralSpec {
    /// The yaw rates the reverse spiral holds: as many as the direct branch has angles, over the range it reached.
    pub fn reverse_rates(&self, direct: &[SpiralPoint]) -> Vec<f64> {
        let (lo, hi) = direct.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.yaw_rate_deg_s), b.max(p.yaw_rate_deg_s))
        });
        let n = self.rudder_deg.len();
        (0..n).map(|i| hi - (hi - lo) * i as f64 / (n - 1) as f64).collect()
    }
}

/// The spiral's report: its points (the direct branches, then the reverse spiral's), the loop width and whether
/// it is stable; the keys of `dorsal spiral --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpiralReport {
    /// Every point, direct branches first.
    pub points: Vec<SpiralPoint>,
    /// The direct spiral's hysteresis ([`loop_width_deg`], deg).
    pub loop_width_deg: f64,
    /// No loop: straight-line stable (Dieudonné).
    pub stable: bool,
}

impl StandardManeuver for SpiralSpec {
    const KEY: &'static str = "spiral";

    const DESCRIPTION: &'static str =
        "Run Dieudonné's direct spiral (and Bech's reverse spiral) and report the curve and its loop";

    const PARAMETERS: &'static [Parameter] = &[
        Parameter::new(
            "rudder",
            "rudder_deg",
            ParameterKind::Angles { default: "25:-25:2.5" },
            "START:STOP:STEP",
            "The first branch's rudder angles, START:STOP:STEP (deg; STEP > 0 walks from START towards STOP) or a list",
        )
        .positional(),
        Parameter::new(
            "hold",
            "hold_s",
            ParameterKind::Positive,
            "S",
            "How long each angle is held (s, at least 1; the direct spiral holds 2 × angles − 1 of them, down and back \
             up, at most 7200 s in all)",
        ),
        Parameter::new(
            "reverse",
            "reverse",
            ParameterKind::Switch,
            "",
            "Also run Bech's reverse spiral over the yaw rates the direct spiral reached",
        ),
    ];

    const RUN_LENGTH: &'static str = "`hold` × the held angles";

    fn from_keywords(kw: &mut Keywords, options: &RunOptions) -> Result<Self, ParameterError> {
        let default = Self::default();
        Ok(Self {
            rudder_deg: kw.numbers("rudder", parse_angles)?.unwrap_or(default.rudder_deg),
            hold_s: kw.positive("hold")?.unwrap_or(default.hold_s),
            reverse: kw.flag("reverse")?,
            dof: options.dof.unwrap_or(default.dof),
            sample_rate_hz: options.sample_rate_hz,
        })
    }

    type Metrics = SpiralReport;

    fn check(&self, vehicle: &Vehicle) -> Result<(), ParameterError> {
        if self.rudder_deg.len() < 2 || self.rudder_deg.len() > MAX_SPIRAL_ANGLES {
            return Err(ParameterError::new(
                "rudder_deg",
                format!("({} angles)", self.rudder_deg.len()),
                format!("a spiral needs 2 to {MAX_SPIRAL_ANGLES} rudder angles"),
            ));
        }
        for &d in &self.rudder_deg {
            check_rudder("rudder_deg", d, vehicle)?;
        }
        // The direct spiral is the longest run (the reverse one holds each of its yaw rates once).
        if self.hold_s.is_nan() || self.hold_s < MIN_HOLD_S {
            return Err(ParameterError::new(
                "hold_s",
                exact_number(self.hold_s),
                format!("at least {MIN_HOLD_S} s (each angle's yaw rate is the mean of its hold's last tenth)"),
            ));
        }
        let held = self.sequence().len();
        let total = self.hold_s * held as f64;
        if total > MAX_DURATION_S {
            return Err(ParameterError::new(
                "hold_s",
                format!(
                    "{} s × {held} held angles ({} down, {} back up) = {} s",
                    exact_number(self.hold_s),
                    self.rudder_deg.len(),
                    held - self.rudder_deg.len(),
                    short_number(total)
                ),
                format!("at most {MAX_DURATION_S} s"),
            ));
        }
        Ok(())
    }

    fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        self.direct(vehicle)
    }

    fn label(&self) -> &'static str {
        "direct"
    }

    fn companions(&self, simulator: &Simulator, primary: &Run) -> Result<Vec<LabelledRun>, RunError> {
        if !self.reverse {
            return Ok(Vec::new());
        }
        let rates = self.reverse_rates(&self.direct_points(primary.result()));
        let reverse = with_settings_of(primary.maneuver(), self.reverse(VehicleChoice::default(), &rates));
        Ok(vec![LabelledRun {
            label: "reverse".into(),
            run: simulator.run(&reverse)?,
        }])
    }

    fn metrics(&self, runs: &[LabelledRun]) -> SpiralReport {
        let mut points = self.direct_points(runs[0].run.result());
        let width = loop_width_deg(&points);
        if let Some(reverse) = runs.get(1) {
            let rates = self.reverse_rates(&points);
            points.extend(self.reverse_points(reverse.run.result(), &rates));
        }
        SpiralReport {
            points,
            loop_width_deg: width,
            stable: width == 0.0,
        }
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &SpiralReport) -> String {
        let what = format!(
            "{} spiral over {} rudder angles held {} s each",
            if self.reverse { "direct and reverse" } else { "direct" },
            self.rudder_deg.len(),
            short_number(self.hold_s)
        );
        let mut s = Summary::new(vehicle, &what, runs);
        s.line(&format!("{:<8} {:>10} {:>14}", "branch", "rudder", "yaw rate"));
        for p in &m.points {
            s.line(&format!(
                "{:<8} {:>8.2} ° {:>9.3} deg/s",
                p.branch, p.rudder_deg, p.yaw_rate_deg_s
            ));
        }
        s.metric(
            "loop width",
            &m.loop_width_deg,
            "deg",
            "rudder range of the hysteresis loop (0: none)",
        );
        s.metric("stable", &m.stable, "", "no loop: straight-line stable (Dieudonné)");
        s.events(runs);
        s.finish()
    }

    fn set_run_settings(&mut self, dof: Dof, sample_rate_hz: f64) {
        self.dof = dof;
        self.sample_rate_hz = sample_rate_hz;
    }
}

impl LabControls for SpiralSpec {
    fn sliders(&self) -> Vec<Slider> {
        let largest = self.rudder_deg.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let step = self
            .rudder_deg
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(f64::INFINITY, f64::min);
        vec![
            Slider::new("largest rudder (deg)", largest, 2.0..=30.0),
            Slider::new(
                "rudder step (deg)",
                if step.is_finite() { step } else { 5.0 },
                1.0..=10.0,
            ),
            Slider::new("hold (s)", self.hold_s, 10.0..=120.0),
        ]
    }

    fn set_slider(&mut self, index: usize, value: f64) {
        let [largest, step, _] = [0, 1, 2].map(|i| self.sliders()[i].value);
        match index {
            0 => self.rudder_deg = spiral_angles(value, step),
            1 => self.rudder_deg = spiral_angles(largest, value),
            _ => self.hold_s = value,
        }
    }

    fn live_rows(&self, run: &RunResult) -> Vec<MetricRow> {
        let done = ((run.end_time_s / self.hold_s).floor() as usize).min(self.sequence().len());
        self.direct_points(run)
            .into_iter()
            .take(done)
            .map(|p| {
                (
                    format!("{} {:+.1}°", p.branch, p.rudder_deg),
                    live_value(Some(p.yaw_rate_deg_s), "deg/s"),
                )
            })
            .collect()
    }
}

impl Swept for SpiralSpec {}

impl Studied for SpiralSpec {}

/// A spiral's first-branch rudder angles from a text (deg): `START:STOP:STEP` in either direction (STEP > 0 walks
/// from START towards STOP, both ends included) or a comma list; at least two angles. The error says what is wrong.
pub fn parse_angles(text: &str) -> Result<Vec<f64>, String> {
    let number = crate::format::parse_finite;
    let values: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err("a range is START:STOP:STEP".into());
        }
        let (start, stop, step) = (number(parts[0])?, number(parts[1])?, number(parts[2])?);
        if step.is_nan() || step <= 0.0 {
            return Err("STEP must be greater than 0".into());
        }
        let count = ((stop - start).abs() / step + 1e-9).floor();
        if count + 1.0 > MAX_SPIRAL_ANGLES as f64 {
            return Err(format!("{} angles, at most {MAX_SPIRAL_ANGLES}", count + 1.0));
        }
        let direction = (stop - start).signum();
        (0..=count as usize)
            .map(|i| ((start + direction * i as f64 * step) * 1e12).round() / 1e12)
            .collect()
    } else {
        text.split(',').map(number).collect::<Result<_, _>>()?
    };
    if values.len() < 2 {
        return Err("a spiral needs at least two rudder angles (the range is empty or a single angle)".into());
    }
    Ok(values)
}

/// A spiral's rudder angles: from +max down to −max in `step` (both ends included).
pub fn spiral_angles(max_deg: f64, step_deg: f64) -> Vec<f64> {
    let (max, step) = (max_deg.abs().max(step_deg.abs()), step_deg.abs().max(0.5));
    let n = (2.0 * max / step).round() as usize;
    (0..=n).map(|i| max - i as f64 * step).collect()
}

/// Yaw rates smaller than this (deg/s) count as zero when the branches are compared: the residue of a decay that
/// a finite hold leaves (0.085 deg/s after 40 s at 0° for the default vehicle), not a loop.
pub const LOOP_YAW_RATE_TOLERANCE_DEG_S: f64 = 0.25;

/// The direct spiral's hysteresis: the rudder span over which the two branches' yaw rates have opposite signs
/// (each beyond [`LOOP_YAW_RATE_TOLERANCE_DEG_S`]), plus one rudder step (0 when they agree everywhere: a stable
/// vehicle).
pub fn loop_width_deg(points: &[SpiralPoint]) -> f64 {
    let down: Vec<&SpiralPoint> = points.iter().filter(|p| p.branch == "down").collect();
    let disagreeing: Vec<f64> = points
        .iter()
        .filter(|p| p.branch == "up")
        .filter_map(|up| {
            let d = down.iter().find(|d| (d.rudder_deg - up.rudder_deg).abs() < 1e-9)?;
            let clear = |r: f64| r.abs() > LOOP_YAW_RATE_TOLERANCE_DEG_S;
            (d.yaw_rate_deg_s * up.yaw_rate_deg_s < 0.0 && clear(d.yaw_rate_deg_s) && clear(up.yaw_rate_deg_s))
                .then_some(up.rudder_deg)
        })
        .collect();
    if disagreeing.is_empty() {
        return 0.0;
    }
    let step = down
        .windows(2)
        .map(|w| (w[1].rudder_deg - w[0].rudder_deg).abs())
        .fold(f64::INFINITY, f64::min);
    let (lo, hi) = disagreeing
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &d| (a.min(d), b.max(d)));
    hi - lo + if step.is_finite() { step } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(rudder_deg: f64, yaw_rate_deg_s: f64, branch: &'static str) -> SpiralPoint {
        SpiralPoint {
            rudder_deg,
            yaw_rate_deg_s,
            branch,
        }
    }

    #[test]
    fn the_loop_width_spans_the_angles_where_the_branches_disagree() {
        let stable = [
            point(1.0, 2.0, "down"),
            point(0.0, 0.0, "down"),
            point(-1.0, -2.0, "down"),
            point(0.0, 0.0, "up"),
            point(1.0, 2.0, "up"),
        ];
        assert_eq!(loop_width_deg(&stable), 0.0);
        let unstable = [
            point(1.0, 2.0, "down"),
            point(0.0, 1.5, "down"),
            point(-1.0, -2.0, "down"),
            point(0.0, -1.5, "up"),
            point(1.0, 2.0, "up"),
        ];
        assert_eq!(loop_width_deg(&unstable), 1.0);
    }
}
