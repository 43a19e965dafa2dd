//! What a standard maneuver is: one trait ([`StandardManeuver`]) that every standard maneuver implements (its typed
//! parameters and their keywords, its program, its companion runs, its typed metrics, its text summary, what the
//! lab, the sweep and the studies ask of it), and the values it deals in (a labelled run, a scalar output, a
//! slider, a live metric row). The registry of them is [`super::catalogue`].

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::error::{ParameterError, StandardError};
use super::keywords::{Keywords, RunOptions};
use super::parameter::Parameter;
use crate::engine::program::{Maneuver, VehicleChoice};
use crate::engine::{RunError, RunResult};
use crate::model::motion::Dof;
use crate::model::vehicle::Vehicle;
use crate::simulator::{Run, Simulator};

/// What a caller's vehicle keywords say of the dorsal fin: retracted (`no_dorsal`), or its geometry given
/// (`dorsal_x`, `dorsal_area`, `dorsal_angle`, `dorsal_span`, `dorsal_root_chord`, `dorsal_tip_chord`,
/// `dorsal_sweep`: each erects it).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FinGiven {
    /// The fin retracted.
    pub retracted: bool,
    /// The first of its geometry's keywords given (each erects the fin), if any.
    pub erected_by: Option<String>,
}

/// One run of a standard maneuver, with the label its outputs carry (`turn`, `starboard`, `port`, `direct`, …).
#[derive(Debug, Clone)]
pub struct LabelledRun {
    /// A path-safe label.
    pub label: String,
    /// The run.
    pub run: Run,
}

/// A standard maneuver: typed parameters (serde: the `[standard]` table of a maneuver file), the program they
/// build, the runs it takes, its metrics (serialised: the subcommand's `--json` keys, and as named scalars) and its
/// text summary. What the lab, the sweep and the studies ask besides are the capabilities [`LabControls`],
/// [`Swept`] and [`Studied`], which the catalogue requires of every maneuver (an empty impl where it has none).
pub trait StandardManeuver: Clone + Default + std::fmt::Debug + PartialEq + Serialize + DeserializeOwned {
    /// The name in files and on the command line (`turn`, `zigzag`, …).
    const KEY: &'static str;

    /// The metrics, serialised with the subcommand's JSON keys.
    type Metrics: Serialize + Clone + std::fmt::Debug;

    /// What it is and what it reports, in one sentence (the subcommand's help).
    const DESCRIPTION: &'static str;

    /// Its parameters, in order ([`Parameter`]: keyword, field, kind, unit, meaning): the command line's flags, the
    /// Python package's keyword arguments, the sweep's axes; a field's problem is reported under its keyword.
    const PARAMETERS: &'static [Parameter];

    /// The keywords that set the length of its runs, for messages (`` `duration` ``, `` `turn_duration` + `after` ``:
    /// keywords in backquotes, [`super::parameter::name_keywords`]).
    const RUN_LENGTH: &'static str = "`duration`";

    /// The parameters from keywords (those of [`StandardManeuver::PARAMETERS`]) and the run's shared settings; what
    /// is not given is the [`Default`]'s.
    fn from_keywords(kw: &mut Keywords, options: &RunOptions) -> Result<Self, ParameterError>;

    /// Whether the dorsal fin is erected at the start, where the parameters decide it (a survey's fin policy);
    /// `None`: as the vehicle has it.
    fn fin_deployed(&self) -> Option<bool> {
        None
    }

    /// Refuses parameters that contradict what the vehicle's keywords say of the fin (a survey that erects a fin
    /// its caller retracted), naming the parameter.
    fn check_fin(&self, _fin: FinGiven) -> Result<(), ParameterError> {
        Ok(())
    }

    /// The parameters a comparison with the fin against without it runs with the fin (`--compare`): these, unless
    /// they keep the fin retracted throughout.
    fn with_fin(&self) -> Self {
        self.clone()
    }

    /// Checks the parameters against the vehicle (its rudder limit, …), naming the field.
    fn check(&self, vehicle: &Vehicle) -> Result<(), ParameterError>;

    /// The primary program: what `--print-maneuver` writes and what a maneuver file of it runs.
    fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver;

    /// The label of the primary run.
    fn label(&self) -> &'static str {
        Self::KEY
    }

    /// The runs besides the primary one that the metrics need (the pull-out's mirrored turn, the reverse spiral),
    /// built with the primary's settings (DOF, sample rate, autopilots, start).
    fn companions(&self, _simulator: &Simulator, _primary: &Run) -> Result<Vec<LabelledRun>, RunError> {
        Ok(Vec::new())
    }

    /// The metrics of the runs (the primary first, then the companions, where they were run).
    fn metrics(&self, runs: &[LabelledRun]) -> Self::Metrics;

    /// The text summary: what was run, each metric with its unit and meaning, the events.
    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], metrics: &Self::Metrics) -> String;

    /// The scalar outputs of one run of its primary program, in order: a sweep's metric columns, a study's
    /// outputs.
    fn scalars(&self, _primary: &RunResult) -> Vec<Scalar> {
        Vec::new()
    }

    /// Sets the run's degrees of freedom and output sample rate (Hz), where the maneuver has them.
    fn set_run_settings(&mut self, dof: Dof, sample_rate_hz: f64);

    /// Copies the maneuver-level settings a file holds outside its `[standard]` table (DOF, sample rate) into
    /// the parameters, so that the metrics of a file's run see what the run did.
    fn adopt(&mut self, maneuver: &Maneuver) {
        self.set_run_settings(maneuver.dof(), maneuver.sample_rate_hz);
    }

    /// Runs the maneuver on `simulator`: its primary program (the flags' settings applied by `settle`), then its
    /// companions.
    fn run_on(
        &self,
        simulator: &Simulator,
        settle: &dyn Fn(Maneuver) -> Maneuver,
    ) -> Result<Vec<LabelledRun>, StandardError> {
        self.check(simulator.vehicle())?;
        let primary = settle(self.maneuver(VehicleChoice::default()));
        self.run_program(simulator, &primary)
    }

    /// Runs a given primary program (a file's, perhaps edited) and the companions.
    fn run_program(&self, simulator: &Simulator, primary: &Maneuver) -> Result<Vec<LabelledRun>, StandardError> {
        let run = simulator.run(primary)?;
        let companions = self.companions(simulator, &run)?;
        let mut runs = vec![LabelledRun {
            label: self.label().to_string(),
            run,
        }];
        runs.extend(companions);
        Ok(runs)
    }
}

/// What the lab asks of a standard maneuver: the parameters its sliders set and the metrics it shows while the run
/// goes on. Every maneuver of the catalogue implements it (an empty impl: no sliders, no live metrics).
pub trait LabControls: StandardManeuver {
    /// The parameters a lab user sets with sliders (pure data: the UI draws them).
    fn sliders(&self) -> Vec<Slider> {
        Vec::new()
    }

    /// Sets the parameter of slider `index` (of [`LabControls::sliders`]) to `value`.
    fn set_slider(&mut self, _index: usize, _value: f64) {}

    /// The metrics known so far of a run in progress (`run` cut at the playhead), as labelled rows for the lab.
    fn live_rows(&self, _run: &RunResult) -> Vec<MetricRow> {
        Vec::new()
    }
}

/// A standard maneuver a sweep may vary (`dorsal sweep --maneuver`, `dorsal.sweep(maneuver=…)`): its swept
/// parameters, set and read by field name. An empty impl: not swept.
pub trait Swept: StandardManeuver {
    /// The parameters a sweep may vary besides `rudder_deg`, by field name (the sweep's CSV columns and recording
    /// paths name them so), in column order; empty: the maneuver is not swept.
    const SWEPT: &'static [&'static str] = &[];

    /// Sets parameter `field` (`rudder_deg` or one of [`Swept::SWEPT`]) to `value`, for a sweep; the
    /// ranges are [`StandardManeuver::check`]'s.
    fn set_parameter(&mut self, field: &str, _value: f64) -> Result<(), ParameterError> {
        Err(unknown_parameter(field, Self::KEY))
    }

    /// The value of swept parameter `field` (one of [`Swept::SWEPT`]); `None` for any other field.
    fn parameter(&self, _field: &str) -> Option<f64> {
        None
    }
}

/// A standard maneuver the studies measure (`sensitivity --maneuver`, `uncertainty --maneuver`): the scalars they
/// read and the maneuver at a rudder angle. An empty impl: not studied.
pub trait Studied: StandardManeuver {
    /// The outputs a study (`sensitivity`, `uncertainty`) measures, as (its key, the scalar it reads); empty: the
    /// maneuver is not studied.
    const STUDIED: &'static [(&'static str, &'static str)] = &[];

    /// The maneuver a study measures at `rudder_deg` (3-DOF, sampled thinly: its outputs do not depend on the
    /// sample rate); `None`: not studied.
    fn studied_at(_rudder_deg: f64) -> Option<Self> {
        None
    }
}

impl Run {
    /// The metrics of the standard maneuver `params` on this run.
    pub fn metrics<S: StandardManeuver>(&self, params: &S) -> S::Metrics {
        params.metrics(std::slice::from_ref(&LabelledRun {
            label: params.label().to_string(),
            run: self.clone(),
        }))
    }
}

/// The error of a parameter a maneuver does not have.
pub fn unknown_parameter(field: &str, key: &str) -> ParameterError {
    ParameterError::new("parameter", field, format!("not a parameter of {key}"))
}

/// One scalar output of a maneuver's run: a sweep's CSV cell, a study's output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scalar {
    /// Its name, with its unit (`radius_m`): the sweep's column.
    pub name: &'static str,
    /// Its value.
    pub value: ScalarValue,
}

/// The value of a [`Scalar`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ScalarValue {
    /// A number, `None` where the run did not reach it, written with `decimals` decimals.
    Number {
        /// The number.
        value: Option<f64>,
        /// Decimals in a CSV cell.
        decimals: usize,
    },
    /// A yes/no outcome.
    Flag(bool),
}

impl Scalar {
    /// A number written with 6 decimals.
    pub fn number(name: &'static str, value: impl Into<Option<f64>>) -> Self {
        Self {
            name,
            value: ScalarValue::Number {
                value: value.into(),
                decimals: 6,
            },
        }
    }

    /// A number written with `decimals` decimals.
    pub fn with_decimals(name: &'static str, value: impl Into<Option<f64>>, decimals: usize) -> Self {
        Self {
            name,
            value: ScalarValue::Number {
                value: value.into(),
                decimals,
            },
        }
    }

    /// A yes/no outcome.
    pub fn flag(name: &'static str, value: bool) -> Self {
        Self {
            name,
            value: ScalarValue::Flag(value),
        }
    }

    /// Its CSV cell ([`ScalarValue::cell`]).
    pub fn cell(&self) -> String {
        self.value.cell()
    }

    /// Its value as a number ([`ScalarValue::number`]).
    pub fn value(&self) -> Option<f64> {
        self.value.number()
    }
}

impl ScalarValue {
    /// Its CSV cell: the number to its decimals (empty where not reached), `true` or `false`.
    pub fn cell(&self) -> String {
        match *self {
            ScalarValue::Number { value, decimals } => value.map_or(String::new(), |v| format!("{v:.decimals$}")),
            ScalarValue::Flag(b) => b.to_string(),
        }
    }

    /// Its value as a number (`None` where not reached; a flag is 1 or 0).
    pub fn number(&self) -> Option<f64> {
        match *self {
            ScalarValue::Number { value, .. } => value,
            ScalarValue::Flag(b) => Some(f64::from(u8::from(b))),
        }
    }
}

/// One labelled metric of a run in progress; `None` while it is not known yet.
pub type MetricRow = (String, Option<String>);

/// A parameter the lab sets with a slider.
#[derive(Debug, Clone, PartialEq)]
pub struct Slider {
    /// What it sets, with its unit (`rudder (deg)`).
    pub label: &'static str,
    /// Its value now.
    pub value: f64,
    /// The slider's range.
    pub range: std::ops::RangeInclusive<f64>,
}

impl Slider {
    /// A slider labelled `label` over `range`, at `value`.
    pub fn new(label: &'static str, value: f64, range: std::ops::RangeInclusive<f64>) -> Self {
        Self { label, value, range }
    }
}

/// Copies a primary program's settings (DOF, sample rate, tolerance, start, autopilots, seabed, current, vehicle) onto a
/// companion program built from the same parameters.
pub fn with_settings_of(primary: &Maneuver, mut companion: Maneuver) -> Maneuver {
    companion.vehicle = primary.vehicle.clone();
    companion.dof = primary.dof;
    companion.sample_rate_hz = primary.sample_rate_hz;
    companion.tolerance = primary.tolerance;
    companion.initial = primary.initial.clone();
    companion.autopilot = primary.autopilot.clone();
    companion.seabed_depth_m = primary.seabed_depth_m;
    companion.current.clone_from(&primary.current);
    companion
}
