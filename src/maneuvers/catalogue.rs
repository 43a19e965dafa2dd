//! The catalogue of standard maneuvers: one trait ([`StandardManeuver`]) that every standard maneuver implements
//! (its typed parameters, its program, its companion runs, its typed metrics, its text summary), and one
//! registration ([`Standard`], the list the CLI, the maneuver files, the lab, the report and the studies dispatch
//! through). Adding a maneuver is one module implementing the trait and one line in `catalogue!`.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::engine::program::{Maneuver, ProgramError, VehicleChoice};
use crate::engine::{RunError, RunResult};
use crate::model::motion::Dof;
use crate::model::vehicle::{Vehicle, VehicleError};
use crate::simulator::{Run, Simulator};

use super::keywords::{KeywordError, Keywords, RunOptions};

use super::depth_change::DepthChangeSpec;
use super::pullout::PulloutSpec;
use super::spiral::SpiralSpec;
use super::survey::SurveySpec;
use super::turn::TurnSpec;
use super::zigzag::ZigzagSpec;

/// One run of a standard maneuver, with the label its outputs carry (`turn`, `starboard`, `port`, `direct`, …).
#[derive(Debug, Clone)]
pub struct LabelledRun {
    /// A path-safe label.
    pub label: String,
    /// The run.
    pub run: Run,
}

/// A parameter of a standard maneuver that is out of range, named as its field is (`rudder_deg`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{field}` {value}: {reason}")]
pub struct ParameterError {
    /// The parameter's field name.
    pub field: &'static str,
    /// The value given, as written.
    pub value: String,
    /// What is wrong and what is allowed.
    pub reason: String,
}

impl ParameterError {
    /// A parameter error for `field` = `value`.
    pub fn new(field: &'static str, value: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        Self {
            field,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// Why a standard maneuver could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StandardError {
    /// A parameter is out of range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The engine refused or could not finish a run.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The vehicle with the fin as the parameters set it is out of range.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
}

/// A standard maneuver: typed parameters (serde: the `[standard]` table of a maneuver file), the program they
/// build, the runs it takes, its metrics (serialised: the subcommand's `--json` keys) and its text summary.
pub trait StandardManeuver:
    Clone + Default + std::fmt::Debug + PartialEq + Serialize + DeserializeOwned + Into<Standard>
{
    /// The name in files and on the command line (`turn`, `zigzag`, …).
    const KEY: &'static str;
    /// The metrics, serialised with the subcommand's JSON keys.
    type Metrics: Serialize + Clone + std::fmt::Debug;

    /// Its parameters by keyword, in order: (the keyword, the field it sets). The keywords are the Python
    /// package's keyword arguments and, with `--` and hyphens (`turn_duration` is `--turn-duration`, `from_` is
    /// `--from`), the command line's flags; a field's problem is reported under its keyword.
    const KEYWORDS: &'static [(&'static str, &'static str)];

    /// The parameters from keywords (those of [`StandardManeuver::KEYWORDS`] and any the maneuver reads beside
    /// them) and the run's shared settings; what is not given is the [`Default`]'s.
    fn from_keywords(kw: &mut Keywords, options: &RunOptions) -> Result<Self, ParameterError>;

    /// Whether the dorsal fin is erected at the start, where the parameters decide it (a survey's fin policy);
    /// `None`: as the vehicle has it.
    fn fin_deployed(&self) -> Option<bool> {
        None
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

    /// The parameters a lab user sets with sliders (pure data: the UI draws them).
    fn sliders(&self) -> Vec<Slider> {
        Vec::new()
    }

    /// Sets the parameter of slider `index` (of [`StandardManeuver::sliders`]) to `value`.
    fn set_slider(&mut self, _index: usize, _value: f64) {}

    /// The metrics known so far of a run in progress (`run` cut at the playhead), as labelled rows for the lab.
    fn live_rows(&self, _run: &RunResult) -> Vec<MetricRow> {
        Vec::new()
    }

    /// The parameters a sweep may vary besides `rudder_deg`, by field name (the sweep's CSV columns and recording
    /// paths name them so), in column order; empty: the maneuver is not swept.
    const SWEPT: &'static [&'static str] = &[];

    /// Sets parameter `field` (`rudder_deg` or one of [`StandardManeuver::SWEPT`]) to `value`, for a sweep; the
    /// ranges are [`StandardManeuver::check`]'s.
    fn set_parameter(&mut self, field: &str, _value: f64) -> Result<(), ParameterError> {
        Err(unknown_parameter(field, Self::KEY))
    }

    /// The scalar outputs of one run of its primary program, in order: a sweep's metric columns, a study's
    /// outputs.
    fn scalars(&self, _primary: &RunResult) -> Vec<Scalar> {
        Vec::new()
    }

    /// The outputs a study (`sensitivity`, `uncertainty`) measures, as (its key, the scalar it reads); empty: the
    /// maneuver is not studied.
    const STUDIED: &'static [(&'static str, &'static str)] = &[];

    /// The maneuver a study measures at `rudder_deg` (3-DOF, sampled thinly: its outputs do not depend on the
    /// sample rate); `None`: not studied.
    fn studied_at(_rudder_deg: f64) -> Option<Self> {
        None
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

    /// Its CSV cell: the number to its decimals (empty where not reached), `true` or `false`.
    pub fn cell(&self) -> String {
        match self.value {
            ScalarValue::Number { value, decimals } => value.map_or(String::new(), |v| format!("{v:.decimals$}")),
            ScalarValue::Flag(b) => b.to_string(),
        }
    }

    /// Its value as a number (`None` where not reached; a flag is 1 or 0).
    pub fn value(&self) -> Option<f64> {
        match self.value {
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

/// Registers the standard maneuvers: the [`Standard`] enum (a maneuver file's `[standard]` table, tagged by
/// `maneuver`), its keys, and its dispatch.
macro_rules! catalogue {
    ($($variant:ident($spec:ty)),+ $(,)?) => {
        /// Any standard maneuver with its parameters: what a maneuver file's `[standard]` table holds.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "maneuver", rename_all = "kebab-case")]
        pub enum Standard {
            $(
                #[doc = concat!("A [`", stringify!($spec), "`].")]
                $variant($spec),
            )+
        }

        impl Standard {
            /// The keys of every standard maneuver, in the catalogue's order.
            pub const KEYS: &'static [&'static str] = &[$(<$spec as StandardManeuver>::KEY),+];

            /// The default parameters of the maneuver named `key`.
            pub fn default_of(key: &str) -> Option<Self> {
                $(
                    if key == <$spec as StandardManeuver>::KEY {
                        return Some(Standard::$variant(<$spec>::default()));
                    }
                )+
                None
            }

            /// The maneuver named `key` from keywords ([`StandardManeuver::from_keywords`]); `None`: no such
            /// maneuver.
            pub fn from_keywords(
                key: &str,
                kw: &mut Keywords,
                options: &RunOptions,
            ) -> Option<Result<Self, ParameterError>> {
                $(
                    if key == <$spec as StandardManeuver>::KEY {
                        return Some(<$spec as StandardManeuver>::from_keywords(kw, options).map(Standard::$variant));
                    }
                )+
                None
            }

            /// Its keywords ([`StandardManeuver::KEYWORDS`]).
            pub fn keywords(&self) -> &'static [(&'static str, &'static str)] {
                match self {
                    $(Standard::$variant(_) => <$spec as StandardManeuver>::KEYWORDS,)+
                }
            }

            /// Whether the fin is erected at the start, where it decides ([`StandardManeuver::fin_deployed`]).
            pub fn fin_deployed(&self) -> Option<bool> {
                match self {
                    $(Standard::$variant(p) => p.fin_deployed(),)+
                }
            }

            /// Its key.
            pub fn key(&self) -> &'static str {
                match self {
                    $(Standard::$variant(_) => <$spec as StandardManeuver>::KEY,)+
                }
            }

            /// Its primary program.
            pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
                match self {
                    $(Standard::$variant(p) => p.maneuver(vehicle),)+
                }
            }

            /// Checks its parameters against the vehicle.
            pub fn check(&self, vehicle: &Vehicle) -> Result<(), ParameterError> {
                match self {
                    $(Standard::$variant(p) => p.check(vehicle),)+
                }
            }

            /// Sets the run's DOF and sample rate ([`StandardManeuver::set_run_settings`]).
            pub fn set_run_settings(&mut self, dof: Dof, sample_rate_hz: f64) {
                match self {
                    $(Standard::$variant(p) => p.set_run_settings(dof, sample_rate_hz),)+
                }
            }

            /// Takes the file's maneuver-level settings into the parameters ([`StandardManeuver::adopt`]).
            pub fn adopt(&mut self, maneuver: &Maneuver) {
                match self {
                    $(Standard::$variant(p) => p.adopt(maneuver),)+
                }
            }

            /// Runs a primary program (a file's) and the companions; the metrics as JSON (the subcommand's keys)
            /// and the text summary.
            pub fn run_program(
                &self,
                simulator: &Simulator,
                primary: &Maneuver,
            ) -> Result<StandardOutcome, StandardError> {
                match self {
                    $(Standard::$variant(p) => {
                        let runs = p.run_program(simulator, primary)?;
                        let metrics = p.metrics(&runs);
                        Ok(StandardOutcome {
                            json: report_json(&metrics, &runs),
                            summary: p.summary(simulator.vehicle(), &runs, &metrics),
                            runs,
                        })
                    })+
                }
            }

            /// The parameters a sweep may vary besides the rudder ([`StandardManeuver::SWEPT`]).
            pub fn swept(&self) -> &'static [&'static str] {
                match self {
                    $(Standard::$variant(_) => <$spec as StandardManeuver>::SWEPT,)+
                }
            }

            /// Sets a parameter ([`StandardManeuver::set_parameter`]).
            pub fn set_parameter(&mut self, field: &str, value: f64) -> Result<(), ParameterError> {
                match self {
                    $(Standard::$variant(p) => p.set_parameter(field, value),)+
                }
            }

            /// The scalar outputs of one run of its primary program ([`StandardManeuver::scalars`]).
            pub fn scalars(&self, primary: &RunResult) -> Vec<Scalar> {
                match self {
                    $(Standard::$variant(p) => p.scalars(primary),)+
                }
            }

            /// The outputs a study of it measures ([`StandardManeuver::STUDIED`]).
            pub fn studied(&self) -> &'static [(&'static str, &'static str)] {
                match self {
                    $(Standard::$variant(_) => <$spec as StandardManeuver>::STUDIED,)+
                }
            }

            /// The maneuver named `key` as a study measures it at `rudder_deg` ([`StandardManeuver::studied_at`]).
            pub fn studied_at(key: &str, rudder_deg: f64) -> Option<Self> {
                $(
                    if key == <$spec as StandardManeuver>::KEY {
                        return <$spec as StandardManeuver>::studied_at(rudder_deg).map(Standard::$variant);
                    }
                )+
                None
            }

            /// The lab's sliders ([`StandardManeuver::sliders`]).
            pub fn sliders(&self) -> Vec<Slider> {
                match self {
                    $(Standard::$variant(p) => p.sliders(),)+
                }
            }

            /// Sets a slider's parameter ([`StandardManeuver::set_slider`]).
            pub fn set_slider(&mut self, index: usize, value: f64) {
                match self {
                    $(Standard::$variant(p) => p.set_slider(index, value),)+
                }
            }

            /// The metrics known so far of a run in progress ([`StandardManeuver::live_rows`]).
            pub fn live_rows(&self, run: &RunResult) -> Vec<MetricRow> {
                match self {
                    $(Standard::$variant(p) => p.live_rows(run),)+
                }
            }
        }

        $(
            impl From<$spec> for Standard {
                fn from(spec: $spec) -> Self {
                    Standard::$variant(spec)
                }
            }
        )+
    };
}

catalogue! {
    Turn(TurnSpec),
    Zigzag(ZigzagSpec),
    Pullout(PulloutSpec),
    Spiral(SpiralSpec),
    DepthChange(DepthChangeSpec),
    Survey(SurveySpec),
}

impl Standard {
    /// The standard maneuver a maneuver file asks for (its `[standard]` table), its maneuver-level settings adopted;
    /// `None` for a file without one. A bad table names the field (`standard.rudder_deg`).
    pub fn of_maneuver(maneuver: &Maneuver) -> Result<Option<Self>, ProgramError> {
        let Some(table) = &maneuver.standard else {
            return Ok(None);
        };
        let bad = |reason: String| ProgramError {
            field: "standard".into(),
            reason,
        };
        match table.get("maneuver").map(|v| v.as_str()) {
            None => return Err(bad(format!("names no `maneuver`; one of {}", Self::KEYS.join(", ")))),
            Some(Some(key)) if Self::KEYS.contains(&key) => {}
            Some(other) => {
                return Err(bad(format!(
                    "`maneuver` = {}: not a standard maneuver; one of {}",
                    other.map_or_else(|| table["maneuver"].to_string(), |k| format!("\"{k}\"")),
                    Self::KEYS.join(", ")
                )))
            }
        }
        let mut standard: Standard = toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| bad(e.message().trim_end().to_string()))?;
        standard.adopt(maneuver);
        Ok(Some(standard))
    }
}

impl Standard {
    /// The maneuver named `key` and the run's settings from keywords, refusing a keyword neither takes.
    pub fn with_keywords(key: &str, mut kw: Keywords) -> Result<(Self, RunOptions), KeywordError> {
        let Some(&key) = Self::KEYS.iter().find(|k| **k == key) else {
            return Err(KeywordError::UnknownManeuver(key.to_string()));
        };
        let options = RunOptions::from_keywords(&mut kw)?;
        let standard = Self::from_keywords(key, &mut kw, &options).expect("a key of the catalogue")?;
        kw.finish(key)?;
        Ok((standard, options))
    }

    /// The keyword of parameter `field` (`rudder_deg` is `rudder`); the shared settings' fields too
    /// (`sample_rate_hz` is `sample_rate`, `initial.depth_m` is `depth`).
    pub fn keyword_of(&self, field: &str) -> Option<&'static str> {
        match field {
            "sample_rate_hz" => Some("sample_rate"),
            "initial.depth_m" => Some("depth"),
            "dof" => Some("dof"),
            _ => self.keywords().iter().find(|(_, f)| *f == field).map(|(k, _)| *k),
        }
    }

    /// Runs the maneuver on `simulator` with the shared settings `options`: its parameters checked against the
    /// vehicle, its program with the settings applied, its companions; the metrics (as the subcommand's `--json`)
    /// and the summary. The fin starts as the parameters decide ([`Standard::fin_deployed`]).
    pub fn run_with(&self, simulator: &Simulator, options: &RunOptions) -> Result<StandardOutcome, StandardError> {
        let simulator = match self.fin_deployed() {
            Some(deployed) => simulator.with_fin_deployed(deployed)?,
            None => simulator.clone(),
        };
        self.check(simulator.vehicle())?;
        let program = self.maneuver(VehicleChoice::default());
        options.check(program.dof())?;
        self.run_program(&simulator, &options.apply(program))
    }

    /// The keys of the maneuvers a sweep may run (those with [`StandardManeuver::SWEPT`] parameters).
    pub fn swept_keys() -> Vec<&'static str> {
        Self::keys_where(|s| !s.swept().is_empty())
    }

    /// The keys of the maneuvers a study may measure (those with [`StandardManeuver::STUDIED`] outputs).
    pub fn studied_keys() -> Vec<&'static str> {
        Self::keys_where(|s| !s.studied().is_empty())
    }

    fn keys_where(keep: impl Fn(&Standard) -> bool) -> Vec<&'static str> {
        Self::KEYS
            .iter()
            .copied()
            .filter(|k| Self::default_of(k).is_some_and(|s| keep(&s)))
            .collect()
    }
}

/// A standard maneuver's runs with its metrics (as JSON) and summary.
#[derive(Debug, Clone)]
pub struct StandardOutcome {
    /// The runs, the primary first.
    pub runs: Vec<LabelledRun>,
    /// The metrics with the subcommand's `--json` keys (`ended_by` and `end_time_s` included).
    pub json: serde_json::Value,
    /// The text summary.
    pub summary: String,
}

/// A standard maneuver's `--json` object: its metrics with `ended_by` and `end_time_s` of the primary run.
pub fn report_json(metrics: &impl Serialize, runs: &[LabelledRun]) -> serde_json::Value {
    let mut json = metrics_json(metrics);
    if let (serde_json::Value::Object(map), Some(first)) = (&mut json, runs.first()) {
        map.insert("ended_by".into(), first.run.ended_by().key().into());
        map.insert("end_time_s".into(), first.run.end_time_s().into());
    }
    json
}

/// Metrics as a JSON value (keys sorted, as every JSON output of dorsal; a non-finite number is null).
pub fn metrics_json(metrics: &impl Serialize) -> serde_json::Value {
    serde_json::to_value(metrics).expect("metrics are plain numbers, strings and lists")
}
