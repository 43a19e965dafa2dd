//! Bech's pull-out test (reference `maneuvering-tests.md` §2; definitions in `docs/metrics.md`): a steady turn at
//! ±δ, then the rudder back to 0. A straight-line-stable vehicle's yaw rate decays to zero, roughly as
//! exp(λ_slow·t); an unstable one keeps a residual yaw rate.

use crate::engine::program::RudderCommand;
use serde::{Deserialize, Serialize};

use super::error::ParameterError;
use super::keywords::{Keywords, RunOptions};
use super::parameter::{Parameter, ParameterKind};
use super::standard::{
    unknown_parameter, with_settings_of, LabControls, LabelledRun, MetricRow, Scalar, Slider, StandardManeuver,
    Studied, Swept,
};
use super::summary::{live_value, row, Summary};
use super::turn::{check_duration, check_rudder};
use crate::analysis::stability::HorizontalStability;
use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::{RunError, RunResult};
use crate::model::motion::Dof;
use crate::model::vehicle::{short_number, Vehicle};
use crate::simulator::{Run, Simulator};

/// A pull-out to run. In a maneuver file's `[standard]` table: `rudder_deg`, `turn_duration_s`, `after_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PulloutSpec {
    /// Rudder angle of the turn (deg).
    pub rudder_deg: f64,
    /// Length of the turn before the release (s).
    pub turn_duration_s: f64,
    /// Time after the release (s).
    pub after_s: f64,
    /// Degrees of freedom.
    #[serde(skip)]
    pub dof: Dof,
    /// Output sample rate (Hz).
    #[serde(skip)]
    pub sample_rate_hz: f64,
}

impl Default for PulloutSpec {
    fn default() -> Self {
        Self {
            rudder_deg: 10.0,
            turn_duration_s: 60.0,
            after_s: 60.0,
            dof: Dof::Three,
            sample_rate_hz: 50.0,
        }
    }
}

/// The residual yaw rate below which the vehicle counts as straight-line stable (deg/s).
pub const STABLE_RESIDUAL_DEG_S: f64 = 0.05;

impl PulloutSpec {
    /// The pull-out as a maneuver file.
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        Maneuver::new(
            format!("pull-out from rudder {:+}°", self.rudder_deg),
            vehicle,
            self.dof,
            self.turn_duration_s + self.after_s,
            self.sample_rate_hz,
            vec![
                Step {
                    label: Some("turn".into()),
                    when: Trigger::TimeS(0.0),
                    rudder: Some(RudderCommand::AngleDeg(self.rudder_deg)),
                    ..Default::default()
                },
                Step {
                    label: Some("release".into()),
                    when: Trigger::TimeS(self.turn_duration_s),
                    rudder: Some(RudderCommand::AngleDeg(0.0)),
                    ..Default::default()
                },
            ],
        )
    }

    /// The same pull-out from the mirrored turn.
    pub fn mirrored(&self) -> Self {
        Self {
            rudder_deg: -self.rudder_deg,
            ..*self
        }
    }
}

/// The pull-out's metrics for one side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PulloutMetrics {
    /// Mean yaw rate over the last 10 % of the turn, before the release (deg/s).
    pub yaw_rate_steady_deg_s: f64,
    /// Yaw rate 10 s after the release (deg/s).
    pub yaw_rate_after_10s_deg_s: Option<f64>,
    /// Yaw rate at the end of the run (deg/s).
    pub residual_yaw_rate_deg_s: f64,
    /// Time constant of the late, linear decay: −1/slope of ln|r| while |r| falls from 2 % to 0.1 % of its value
    /// at the release (s; earlier, the quadratic cross-flow damping and the speed's recovery make the decay
    /// faster); None when it does not decay that far.
    pub decay_time_constant_s: Option<f64>,
    /// |residual| below [`STABLE_RESIDUAL_DEG_S`].
    pub stable: bool,
}

impl PulloutMetrics {
    /// Computes the metrics from the run's dense output.
    pub fn from_run(run: &RunResult, spec: &PulloutSpec) -> Self {
        let traj = &run.trajectory;
        let release = spec.turn_duration_s.min(run.end_time_s);
        let end = run.end_time_s;
        let r = |t: f64| traj.state_at(t).rate_rad_s.z;
        let steady = traj.mean(0.9 * release, release, |s| s.rate_rad_s.z);
        let at_release = r(release).abs();
        let mut points = Vec::new();
        let step = 0.05;
        let mut t = release;
        while t <= end {
            let value = r(t).abs();
            if value <= 0.02 * at_release && value >= 0.001 * at_release {
                points.push((t, value.ln()));
            }
            if value < 0.001 * at_release {
                break;
            }
            t += step;
        }
        let decay_time_constant_s = (points.len() >= 10)
            .then(|| {
                let n = points.len() as f64;
                let (mt, my) = points.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
                let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), p| {
                    (a + (p.0 - mt) * (p.1 - my), b + (p.0 - mt).powi(2))
                });
                let slope = sxy / sxx;
                (slope < 0.0).then(|| -1.0 / slope)
            })
            .flatten();
        let residual = r(end).to_degrees();
        Self {
            yaw_rate_steady_deg_s: steady.to_degrees(),
            yaw_rate_after_10s_deg_s: (release + 10.0 <= end).then(|| r(release + 10.0).to_degrees()),
            residual_yaw_rate_deg_s: residual,
            decay_time_constant_s,
            stable: residual.abs() < STABLE_RESIDUAL_DEG_S,
        }
    }
}

/// The pull-out's report: the starboard turn's metrics, the port turn's, the linear model's time constant; the
/// keys of `dorsal pullout --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PulloutReport {
    /// The first side's metrics (starboard for a positive rudder).
    #[serde(flatten)]
    pub first: PulloutMetrics,
    /// The mirrored turn's metrics (where it was run).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub port: Option<PulloutMetrics>,
    /// The slow sway–yaw eigenvalue's time constant of the linear model (s); null where the fin's angle leaves no
    /// straight-run trim within the rudder's limits.
    pub linear_time_constant_s: Option<f64>,
}

impl StandardManeuver for PulloutSpec {
    const KEY: &'static str = "pullout";

    const DESCRIPTION: &'static str =
        "Run Bech's pull-out from starboard and port turns and report the yaw-rate decay and residual";

    const PARAMETERS: &'static [Parameter] = &[
        Parameter::new(
            "rudder",
            "rudder_deg",
            ParameterKind::Number,
            "DEG",
            "Rudder angle of the turn (deg, within the vehicle's limit, not 0)",
        )
        .positional(),
        Parameter::new(
            "turn_duration",
            "turn_duration_s",
            ParameterKind::Positive,
            "S",
            "Length of the turn before the rudder returns to 0 (s)",
        ),
        Parameter::new(
            "after",
            "after_s",
            ParameterKind::Positive,
            "S",
            "Time simulated after the release (s, at least 10; turn + after at most 7200)",
        ),
    ];

    const RUN_LENGTH: &'static str = "`turn_duration` + `after`";

    fn from_keywords(kw: &mut Keywords, options: &RunOptions) -> Result<Self, ParameterError> {
        let default = Self::default();
        Ok(Self {
            // The mirrored turn is run too: the sign of the angle does not matter.
            rudder_deg: kw.number("rudder")?.unwrap_or(default.rudder_deg).abs(),
            turn_duration_s: kw.positive("turn_duration")?.unwrap_or(default.turn_duration_s),
            after_s: kw.positive("after")?.unwrap_or(default.after_s),
            dof: options.dof.unwrap_or(default.dof),
            sample_rate_hz: options.sample_rate_hz,
        })
    }

    type Metrics = PulloutReport;

    fn check(&self, vehicle: &Vehicle) -> Result<(), ParameterError> {
        if self.rudder_deg == 0.0 {
            return Err(ParameterError::new("rudder_deg", 0, "a pull-out needs a turn"));
        }
        check_rudder("rudder_deg", self.rudder_deg, vehicle)?;
        if self.after_s.is_nan() || self.after_s < 10.0 {
            return Err(ParameterError::new(
                "after_s",
                self.after_s,
                "at least 10 s (the yaw rate 10 s after the release is reported)",
            ));
        }
        check_duration("turn_duration_s", self.turn_duration_s)?;
        check_duration("turn_duration_s + after_s", self.turn_duration_s + self.after_s)
    }

    fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        PulloutSpec::maneuver(self, vehicle)
    }

    fn label(&self) -> &'static str {
        "starboard"
    }

    fn companions(&self, simulator: &Simulator, primary: &Run) -> Result<Vec<LabelledRun>, RunError> {
        let port = with_settings_of(primary.maneuver(), self.mirrored().maneuver(VehicleChoice::default()));
        Ok(vec![LabelledRun {
            label: "port".into(),
            run: simulator.run(&port)?,
        }])
    }

    fn metrics(&self, runs: &[LabelledRun]) -> PulloutReport {
        let first = &runs[0].run;
        // What the linear model predicts for the decay: the slow sway–yaw eigenvalue's time constant.
        let model = first.models().nearest(first.result().last().fin_fraction);
        let linear = HorizontalStability::of_straight_run(model).ok();
        PulloutReport {
            first: PulloutMetrics::from_run(first.result(), self),
            port: runs
                .get(1)
                .map(|port| PulloutMetrics::from_run(port.run.result(), &self.mirrored())),
            linear_time_constant_s: linear.map(|l| l.slow_time_constant_s()),
        }
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &PulloutReport) -> String {
        let what = format!(
            "pull-out after a {} s turn at rudder ±{}°, {} s after the release",
            short_number(self.turn_duration_s),
            short_number(self.rudder_deg.abs()),
            short_number(self.after_s)
        );
        let mut s = Summary::new(vehicle, &what, runs);
        for (side, v) in [("starboard turn", Some(&m.first)), ("port turn", m.port.as_ref())] {
            let Some(v) = v else { continue };
            s.line(&format!("{side}:"));
            s.metric(
                "steady yaw rate",
                &v.yaw_rate_steady_deg_s,
                "deg/s",
                "in the turn, before the release",
            );
            s.metric(
                "yaw rate after 10 s",
                &v.yaw_rate_after_10s_deg_s,
                "deg/s",
                "10 s after the release",
            );
            s.metric(
                "residual yaw rate",
                &v.residual_yaw_rate_deg_s,
                "deg/s",
                "at the end (0: stable straight)",
            );
            s.metric(
                "decay time constant",
                &v.decay_time_constant_s,
                "s",
                "of the yaw rate's decay (fit)",
            );
            s.metric("stable", &v.stable, "", "the yaw rate decays to 0 (Bech)");
        }
        s.metric(
            "linear time constant",
            &m.linear_time_constant_s,
            "s",
            "of the slow sway–yaw mode",
        );
        s.events(runs);
        s.finish()
    }

    fn set_run_settings(&mut self, dof: Dof, sample_rate_hz: f64) {
        self.dof = dof;
        self.sample_rate_hz = sample_rate_hz;
    }

    /// The starboard turn's pull-out (a sweep runs no port companion).
    fn scalars(&self, primary: &RunResult) -> Vec<Scalar> {
        let m = PulloutMetrics::from_run(primary, self);
        vec![
            Scalar::number("yaw_rate_steady_deg_s", m.yaw_rate_steady_deg_s),
            Scalar::number("yaw_rate_after_10s_deg_s", m.yaw_rate_after_10s_deg_s),
            Scalar::number("residual_yaw_rate_deg_s", m.residual_yaw_rate_deg_s),
            Scalar::number("decay_time_constant_s", m.decay_time_constant_s),
            Scalar::flag("stable", m.stable),
        ]
    }
}

impl LabControls for PulloutSpec {
    fn sliders(&self) -> Vec<Slider> {
        vec![
            Slider::new("rudder (deg)", self.rudder_deg, -30.0..=30.0),
            Slider::new("turn (s)", self.turn_duration_s, 5.0..=300.0),
            Slider::new("after release (s)", self.after_s, 5.0..=300.0),
        ]
    }

    fn set_slider(&mut self, index: usize, value: f64) {
        match index {
            0 => self.rudder_deg = value,
            1 => self.turn_duration_s = value,
            _ => self.after_s = value,
        }
    }

    fn live_rows(&self, run: &RunResult) -> Vec<MetricRow> {
        let released = run.end_time_s > self.turn_duration_s;
        let m = PulloutMetrics::from_run(run, self);
        vec![
            row("steady yaw rate", live_value(Some(m.yaw_rate_steady_deg_s), "deg/s")),
            row(
                "yaw rate 10 s after release",
                live_value(m.yaw_rate_after_10s_deg_s.filter(|_| released), "deg/s"),
            ),
            row(
                "residual yaw rate",
                live_value(Some(m.residual_yaw_rate_deg_s).filter(|_| released), "deg/s"),
            ),
            row(
                "decay time constant",
                live_value(m.decay_time_constant_s.filter(|_| released), "s"),
            ),
            row(
                "straight-line stable",
                released.then(|| if m.stable { "yes" } else { "no" }.to_string()),
            ),
        ]
    }
}

impl Swept for PulloutSpec {
    const SWEPT: &'static [&'static str] = &["turn_duration_s", "after_s"];

    fn set_parameter(&mut self, field: &str, value: f64) -> Result<(), ParameterError> {
        match field {
            "rudder_deg" => self.rudder_deg = value,
            "turn_duration_s" => self.turn_duration_s = value,
            "after_s" => self.after_s = value,
            _ => return Err(unknown_parameter(field, Self::KEY)),
        }
        Ok(())
    }

    fn parameter(&self, field: &str) -> Option<f64> {
        match field {
            "turn_duration_s" => Some(self.turn_duration_s),
            "after_s" => Some(self.after_s),
            _ => None,
        }
    }
}

impl Studied for PulloutSpec {}
