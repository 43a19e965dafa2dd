//! The catalogue of standard maneuvers: one registration ([`Standard`], the list the CLI, the Python package, the
//! maneuver files, the lab, the report and the studies dispatch through) of the maneuvers that implement
//! [`StandardManeuver`]. Adding a maneuver is one module implementing the trait and one line in `catalogue!`.

use serde::{Deserialize, Serialize};

use super::error::{ParameterError, StandardError};
use super::keywords::{KeywordError, Keywords, RunOptions};
use super::parameter::Parameter;
use super::standard::{
    FinGiven, LabControls, LabelledRun, MetricRow, Scalar, Slider, StandardManeuver, Studied, Swept,
};
use crate::engine::program::{Maneuver, ProgramError, VehicleChoice};
use crate::engine::RunResult;
use crate::model::motion::Dof;
use crate::model::vehicle::Vehicle;
use crate::simulator::Simulator;

/// Registers the standard maneuvers: the [`Standard`] enum (a maneuver file's `[standard]` table, tagged by
/// `maneuver`), its keys, and its dispatch.
macro_rules! catalogue {
    ($($variant:ident($spec:ty)),+ $(,)?) => {
        /// Any standard maneuver with its parameters: what a maneuver file's `[standard]` table holds.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "maneuver", rename_all = "kebab-case")]
        pub enum Standard {
            $(
                #[doc = concat!("The maneuver `", stringify!($variant), "` with its parameters.")]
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

            /// Its parameters ([`StandardManeuver::PARAMETERS`]).
            pub fn parameters(&self) -> &'static [Parameter] {
                match self {
                    $(Standard::$variant(_) => <$spec as StandardManeuver>::PARAMETERS,)+
                }
            }

            /// What it is, in one sentence ([`StandardManeuver::DESCRIPTION`]).
            pub fn description(&self) -> &'static str {
                match self {
                    $(Standard::$variant(_) => <$spec as StandardManeuver>::DESCRIPTION,)+
                }
            }

            /// The keywords that set its runs' length ([`StandardManeuver::RUN_LENGTH`]).
            pub fn run_length(&self) -> &'static str {
                match self {
                    $(Standard::$variant(_) => <$spec as StandardManeuver>::RUN_LENGTH,)+
                }
            }

            /// Whether the fin is erected at the start, where it decides ([`StandardManeuver::fin_deployed`]).
            pub fn fin_deployed(&self) -> Option<bool> {
                match self {
                    $(Standard::$variant(p) => p.fin_deployed(),)+
                }
            }

            /// Refuses parameters that contradict the caller's fin ([`StandardManeuver::check_fin`]).
            pub fn check_fin(&self, fin: FinGiven) -> Result<(), ParameterError> {
                match self {
                    $(Standard::$variant(p) => p.check_fin(fin),)+
                }
            }

            /// The parameters a comparison runs with the fin ([`StandardManeuver::with_fin`]).
            pub fn with_fin(&self) -> Self {
                match self {
                    $(Standard::$variant(p) => Standard::$variant(p.with_fin()),)+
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

            /// Runs a primary program (a file's) and the companions; the metrics as JSON (the subcommand's keys).
            pub fn run_program(
                &self,
                simulator: &Simulator,
                primary: &Maneuver,
            ) -> Result<StandardOutcome, StandardError> {
                match self {
                    $(Standard::$variant(p) => {
                        let runs = p.run_program(simulator, primary)?;
                        Ok(StandardOutcome {
                            json: report_json(&p.metrics(&runs), &runs),
                            runs,
                            standard: self.clone(),
                        })
                    })+
                }
            }

            /// The text summary of its runs on `vehicle` ([`StandardManeuver::summary`]).
            pub fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun]) -> String {
                match self {
                    $(Standard::$variant(p) => p.summary(vehicle, runs, &p.metrics(runs)),)+
                }
            }

            /// The parameters a sweep may vary besides the rudder ([`Swept::SWEPT`]).
            pub fn swept(&self) -> &'static [&'static str] {
                match self {
                    $(Standard::$variant(_) => <$spec as Swept>::SWEPT,)+
                }
            }

            /// Sets a parameter ([`Swept::set_parameter`]).
            pub fn set_parameter(&mut self, field: &str, value: f64) -> Result<(), ParameterError> {
                match self {
                    $(Standard::$variant(p) => p.set_parameter(field, value),)+
                }
            }

            /// The value of a swept parameter ([`Swept::parameter`]).
            pub fn parameter(&self, field: &str) -> Option<f64> {
                match self {
                    $(Standard::$variant(p) => p.parameter(field),)+
                }
            }

            /// The scalar outputs of one run of its primary program ([`StandardManeuver::scalars`]).
            pub fn scalars(&self, primary: &RunResult) -> Vec<Scalar> {
                match self {
                    $(Standard::$variant(p) => p.scalars(primary),)+
                }
            }

            /// The outputs a study of it measures ([`Studied::STUDIED`]).
            pub fn studied(&self) -> &'static [(&'static str, &'static str)] {
                match self {
                    $(Standard::$variant(_) => <$spec as Studied>::STUDIED,)+
                }
            }

            /// The maneuver named `key` as a study measures it at `rudder_deg` ([`Studied::studied_at`]).
            pub fn studied_at(key: &str, rudder_deg: f64) -> Option<Self> {
                $(
                    if key == <$spec as StandardManeuver>::KEY {
                        return <$spec as Studied>::studied_at(rudder_deg).map(Standard::$variant);
                    }
                )+
                None
            }

            /// The lab's sliders ([`LabControls::sliders`]).
            pub fn sliders(&self) -> Vec<Slider> {
                match self {
                    $(Standard::$variant(p) => p.sliders(),)+
                }
            }

            /// Sets a slider's parameter ([`LabControls::set_slider`]).
            pub fn set_slider(&mut self, index: usize, value: f64) {
                match self {
                    $(Standard::$variant(p) => p.set_slider(index, value),)+
                }
            }

            /// The metrics known so far of a run in progress ([`LabControls::live_rows`]).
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

// One line per maneuver: its variant and its parameters' type.
catalogue! {
    Turn(super::turn::TurnSpec),
    Zigzag(super::zigzag::ZigzagSpec),
    Pullout(super::pullout::PulloutSpec),
    Spiral(super::spiral::SpiralSpec),
    DepthChange(super::depth_change::DepthChangeSpec),
    Survey(super::survey::SurveySpec),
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
            _ => self.parameters().iter().find(|p| p.field == field).map(|p| p.keyword),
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

    /// The keys of the maneuvers a sweep may run (those with [`Swept::SWEPT`] parameters).
    pub fn swept_keys() -> Vec<&'static str> {
        Self::keys_where(|s| !s.swept().is_empty())
    }

    /// The keys of the maneuvers a study may measure (those with [`Studied::STUDIED`] outputs).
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

/// A standard maneuver's runs with its metrics (as JSON).
#[derive(Debug, Clone)]
pub struct StandardOutcome {
    /// The runs, the primary first.
    pub runs: Vec<LabelledRun>,
    /// The metrics with the subcommand's `--json` keys (`ended_by` and `end_time_s` included).
    pub json: serde_json::Value,
    /// The maneuver that was run.
    pub standard: Standard,
}

impl StandardOutcome {
    /// The text summary of the runs on `vehicle` (made when asked: a JSON output needs none).
    pub fn summary(&self, vehicle: &Vehicle) -> String {
        self.standard.summary(vehicle, &self.runs)
    }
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
