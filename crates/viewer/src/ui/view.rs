//! What the panels share: what they show besides the settings ([`LabView`]), what they ask for ([`Actions`]),
//! the colours of the vehicle and the ghost, and the commands the free run's controls give.

use std::path::PathBuf;

use super::settings::ViewerSettings;
use dorsal_core::engine::program::{FinCommand, RudderCommand, Step};
use dorsal_core::maneuvers::scenario::Scenario;
use dorsal_core::model::forces::Family;
use dorsal_core::model::table::Entry;
use dorsal_lab::lab::design::DesignFront;
use dorsal_lab::lab::metrics::MetricRow;
use dorsal_lab::lab::prediction::Prediction;
use dorsal_lab::lab::session::Session;
use dorsal_lab::lab::tank::RunIdentification;

/// What the panels show besides the settings.
pub struct LabView<'a> {
    /// The running session.
    pub session: &'a Session,
    /// The steady-turn prediction at the free run's rudder, or why there is none.
    pub prediction: &'a Result<Prediction, dorsal_lab::lab::prediction::PredictionError>,
    /// The derived coefficients of the current vehicle.
    pub coefficients: &'a [Entry],
    /// A status line (recording saved, errors).
    pub status: &'a str,
    /// The running scenario's title and caption.
    pub caption: Option<(&'a str, &'a str)>,
    /// The running maneuver's metrics known so far.
    pub metrics: &'a [MetricRow],
    /// The shipped scenarios.
    pub scenarios: &'a [Scenario],
    /// The vehicle's name or file.
    pub vehicle_name: &'a str,
    /// The force family hovered last frame (here or in 3-D).
    pub hovered: Option<Family>,
    /// What the platform offers (files, recordings).
    pub platform: Platform,
    /// The last identification of the session's run (the tank window's).
    pub identification: Option<&'a RunIdentification>,
    /// The fin designer's last front (its window's), or why there is none.
    pub design: Option<&'a Result<DesignFront, String>>,
    /// What runs where it is not the picker's maneuver (`mission`, `scenario`, `file`).
    pub running: Option<String>,
}

/// What the platform the lab runs on can do with files: the panels offer only what it can.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// Files are opened by typing a path (native); else by the browser's file picker.
    pub paths: bool,
    /// Sessions can be saved as rerun recordings (native only: the web build has no recording layer).
    pub recordings: bool,
}

/// What the user asked for this frame, besides changing settings.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Actions {
    /// The vehicle's geometry or speed changed (the program runs again on it).
    pub vehicle_changed: bool,
    /// The ghost changed.
    pub ghost_changed: bool,
    /// Restart the running maneuver from t = 0.
    pub restart: bool,
    /// The picker's maneuver or its parameters changed: run it from t = 0.
    pub pick: bool,
    /// Commands at the playhead (rudder, setpoints, fin).
    pub commands: Vec<Step>,
    /// Move the playhead here (s).
    pub seek_s: Option<f64>,
    /// Advance one output sample (paused).
    pub single_step: bool,
    /// Save the session as a rerun recording.
    pub record: bool,
    /// Save a screenshot of the window.
    pub screenshot: bool,
    /// Save the session's program as a maneuver file.
    pub save_maneuver: bool,
    /// Save the vehicle's time history as CSV.
    pub save_csv: bool,
    /// Ask the platform's file picker for a vehicle, maneuver or scenario file (the web page).
    pub open_picker: bool,
    /// Run a shipped scenario (its index).
    pub scenario: Option<usize>,
    /// Open a vehicle, maneuver or scenario file.
    pub open_path: Option<PathBuf>,
    /// Switch to a preset vehicle.
    pub preset: Option<String>,
    /// The force family under the pointer in a panel.
    pub hovered: Option<Family>,
    /// Identify the session's run up to the playhead (the tank window's button).
    pub identify_run: bool,
    /// Design the fin for the tightest turn at this rudder against drag (the designer window's button).
    pub design_rudder_deg: Option<f64>,
}

/// A slider whose readout is the one formatter's ([`dorsal_core::format::readout`]: no `-0.000`).
pub(super) fn slider(value: &mut f64, range: std::ops::RangeInclusive<f64>) -> egui::Slider<'_> {
    egui::Slider::new(value, range).custom_formatter(dorsal_core::format::readout)
}

/// sRGB bytes as an egui colour.
pub(super) const fn color32(c: [u8; 3]) -> egui::Color32 {
    egui::Color32::from_rgb(c[0], c[1], c[2])
}

/// Colour of the vehicle's lines in the plots (the 3-D trail's; the report's "with fin").
pub(super) const MAIN_COLOR: egui::Color32 = color32(dorsal_outputs::style::VEHICLE_COLOR);
/// Colour of the ghost's lines (its hull's; the report's "bare").
pub(super) const GHOST_COLOR: egui::Color32 = color32(dorsal_outputs::style::GHOST_COLOR);

/// The rudder command of a free run: the rudder slider's angle.
pub(super) fn rudder_command(settings: &ViewerSettings) -> Step {
    Step {
        rudder: Some(RudderCommand::AngleDeg(settings.rudder_deg)),
        ..Default::default()
    }
}

/// The fin command that erects or folds it as the checkbox now says.
pub(super) fn fin_command(settings: &ViewerSettings) -> Step {
    Step {
        dorsal: Some(if settings.dorsal_deployed {
            FinCommand::Deploy
        } else {
            FinCommand::Retract
        }),
        ..Default::default()
    }
}
