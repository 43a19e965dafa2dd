//! Lessons shipped in `assets/scenarios/`: a maneuver file (the `[maneuver]` table, the format of `dorsal run`)
//! with a title, a caption of two or three sentences and what the ghost shows; and the reading of a file that is
//! either ([`parse_maneuver_file`]).

use serde::Deserialize;

use crate::engine::guidance::Guidance;
use crate::engine::program::{Maneuver, ProgramError, VehicleChoice};

/// What a scenario's ghost is.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub enum ScenarioGhost {
    /// The same vehicle without its dorsal fin.
    WithoutFin,
    /// Another vehicle (preset or file, and its fin).
    Vehicle(VehicleChoice),
    /// The same vehicle flying the mission with another guidance (`ghost = { guidance = { law = "los" } }`).
    Guidance(Guidance),
    /// The same vehicle and program in a calm sea (`ghost = "calm-sea"`; the maneuver has `[waves]`).
    CalmSea,
}

/// One lesson.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The menu entry.
    pub title: String,
    /// What to look at, in two or three sentences.
    pub caption: String,
    /// The ghost, if the lesson has one.
    #[serde(default)]
    pub ghost: Option<ScenarioGhost>,
    /// The maneuver (its `vehicle` table names the vehicle).
    pub maneuver: Maneuver,
}

/// The scenarios shipped with dorsal, embedded at build time (file name, text).
pub const SHIPPED: [(&str, &str); 8] = [
    (
        "counter-rotated-fin.toml",
        include_str!("../../../../assets/scenarios/counter-rotated-fin.toml"),
    ),
    (
        "sign-of-yrdot.toml",
        include_str!("../../../../assets/scenarios/sign-of-yrdot.toml"),
    ),
    (
        "zigzag-overshoot.toml",
        include_str!("../../../../assets/scenarios/zigzag-overshoot.toml"),
    ),
    (
        "fin-deployed-mid-turn.toml",
        include_str!("../../../../assets/scenarios/fin-deployed-mid-turn.toml"),
    ),
    (
        "depth-keeping-in-a-tight-turn.toml",
        include_str!("../../../../assets/scenarios/depth-keeping-in-a-tight-turn.toml"),
    ),
    (
        "los-vs-alos-in-a-cross-current.toml",
        include_str!("../../../../assets/scenarios/los-vs-alos-in-a-cross-current.toml"),
    ),
    (
        "the-fin-on-a-survey.toml",
        include_str!("../../../../assets/scenarios/the-fin-on-a-survey.toml"),
    ),
    (
        "periscope-depth.toml",
        include_str!("../../../../assets/scenarios/periscope-depth.toml"),
    ),
];

impl Scenario {
    /// Parses a scenario file (unknown fields refused, the maneuver validated).
    pub fn from_toml_str(text: &str) -> Result<Self, ProgramError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| ProgramError {
            field: "(scenario)".into(),
            reason: e.to_string().trim_end().to_string(),
        })?;
        if let Some(toml::Value::Table(maneuver)) = table.get("maneuver") {
            crate::engine::program::check_triggers(maneuver).map_err(|e| ProgramError {
                field: format!("maneuver.{}", e.field),
                reason: e.reason,
            })?;
        }
        let scenario: Scenario = crate::toml_strict::from_str(text).map_err(|reason| ProgramError {
            field: "(scenario)".into(),
            reason,
        })?;
        scenario.maneuver.validate()?;
        if let Some(ScenarioGhost::Guidance(guidance)) = &scenario.ghost {
            let (waypoints, _) = scenario.maneuver.mission().ok_or_else(|| ProgramError {
                field: "ghost.guidance".into(),
                reason: "a ghost with another guidance needs a mission ([[maneuver.waypoint]])".into(),
            })?;
            guidance.validate(waypoints).map_err(|e| ProgramError {
                field: format!("ghost.guidance.{}", e.field.trim_start_matches("guidance.")),
                reason: e.reason,
            })?;
        }
        if scenario.ghost == Some(ScenarioGhost::CalmSea) && scenario.maneuver.waves.is_none() {
            return Err(ProgramError {
                field: "ghost".into(),
                reason: "a ghost in a calm sea needs waves ([maneuver.waves])".into(),
            });
        }
        Ok(scenario)
    }

    /// Every shipped scenario.
    pub fn shipped() -> Vec<Scenario> {
        SHIPPED
            .iter()
            .map(|(name, text)| {
                Self::from_toml_str(text).unwrap_or_else(|e| panic!("shipped scenario {name} is valid: {e}"))
            })
            .collect()
    }
}

/// What a scenario adds to its maneuver: its title and its ghost.
pub type ScenarioParts = (String, Option<ScenarioGhost>);

/// Why a file is not a maneuver to run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ManeuverFileError {
    /// The file is a vehicle file.
    #[error(
        "a vehicle file, not a maneuver: give it as --vehicle FILE to a maneuver subcommand, or name it in a \
         maneuver file's [vehicle] preset"
    )]
    VehicleFile,
    /// The maneuver (or the scenario) is not valid.
    #[error(transparent)]
    Program(#[from] ProgramError),
}

/// A maneuver file, or a scenario (a `[maneuver]` table with a title and a caption), whose maneuver is returned
/// with the scenario's title and ghost; a vehicle file is refused, saying what it is.
pub fn parse_maneuver_file(text: &str) -> Result<(Maneuver, Option<ScenarioParts>), ManeuverFileError> {
    let table = text.parse::<toml::Table>().unwrap_or_default();
    if table.contains_key("hull") && table.contains_key("dorsal_fin") {
        return Err(ManeuverFileError::VehicleFile);
    }
    if table.contains_key("maneuver") {
        let scenario = Scenario::from_toml_str(text)?;
        Ok((scenario.maneuver, Some((scenario.title, scenario.ghost))))
    } else {
        Ok((Maneuver::from_toml_str(text)?, None))
    }
}
