//! The egui panels of the viewer lab: controls and the maneuver picker, live plots with the timeline, the
//! free-body diagram, the stability panel, the 6-DOF instruments and the shortcuts. They edit
//! [`settings::ViewerSettings`] and report [`Actions`]; they never touch the session or the model directly.

mod controls;
pub mod fonts;
mod free_body;
pub use free_body::diagram_rect;
mod instruments;
mod plots;
pub mod settings;
mod stability;

use crate::engine::program::RudderCommand;
use std::path::PathBuf;

use crate::analysis::prediction::Prediction;
use crate::engine::program::{FinCommand, Step};
use crate::lab::metrics::MetricRow;
use crate::lab::session::Session;
use crate::maneuvers::scenario::Scenario;
use crate::model::forces::Family;
use crate::model::table::Entry;
use settings::{GhostSetting, ViewerSettings};

/// What the panels show besides the settings.
pub struct LabView<'a> {
    /// The running session.
    pub session: &'a Session,
    /// The steady-turn prediction at the free run's rudder, or why there is none.
    pub prediction: &'a Result<Prediction, crate::analysis::prediction::PredictionError>,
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
}

/// sRGB bytes as an egui colour.
const fn color32(c: [u8; 3]) -> egui::Color32 {
    egui::Color32::from_rgb(c[0], c[1], c[2])
}

/// Colour of the vehicle's lines in the plots (the 3-D trail's; the report's "with fin").
const MAIN_COLOR: egui::Color32 = color32(crate::style::VEHICLE_COLOR);
/// Colour of the ghost's lines (its hull's; the report's "bare").
const GHOST_COLOR: egui::Color32 = color32(crate::style::GHOST_COLOR);

/// The keyboard shortcuts, as the help window lists them.
pub const SHORTCUTS: [(&str, &str); 10] = [
    ("Space", "pause / run"),
    ("1 – 6", "pick free run, turn, zig-zag, pull-out, spiral, depth change"),
    ("R", "restart the maneuver"),
    ("← / →", "rudder 1° to port / starboard (a command at the playhead)"),
    ("F", "erect / fold the dorsal fin"),
    ("G", "ghost on / off (the vehicle without its fin)"),
    (".", "one step (paused)"),
    ("Home", "back to t = 0 (paused)"),
    ("H", "this help"),
    ("drag / wheel", "orbit / zoom the camera"),
];

/// Sets up a context for the lab's panels: windows and popups are opaque rectangles, without drop shadows or
/// rounded corners, so that the painter can keep them in a layer and copy them (`viewer::paint`); text in the lab's
/// font ([`fonts`]).
pub fn configure(ctx: &egui::Context) {
    ctx.set_fonts(fonts::definitions());
    ctx.global_style_mut(|style| {
        let v = &mut style.visuals;
        v.window_shadow = egui::Shadow::NONE;
        v.popup_shadow = egui::Shadow::NONE;
        v.window_corner_radius = egui::CornerRadius::ZERO;
        v.menu_corner_radius = egui::CornerRadius::ZERO;
    });
}

/// Draws the whole lab UI; returns the actions and the rectangle left for the 3-D scene (points).
pub fn draw(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &LabView) -> (Actions, egui::Rect) {
    let mut actions = Actions::default();
    shortcuts(ui.ctx(), settings, view, &mut actions);
    controls::panel(ui, settings, view, &mut actions);
    plots::panel(ui, settings, view, &mut actions);
    let scene = ui.available_rect_before_wrap();
    let ctx = ui.ctx().clone();
    if settings.show_free_body {
        free_body::window(&ctx, settings, view, scene, &mut actions);
    }
    if settings.show_stability {
        stability::window(&ctx, view, scene);
    }
    instruments::overlay(&ctx, view, scene);
    if let Some((title, caption)) = view.caption {
        egui::Area::new(egui::Id::unique("caption"))
            .fixed_pos(scene.center_bottom() + egui::vec2(-260.0, -96.0))
            .fade_in(false)
            .show(&ctx, |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.set_max_width(520.0);
                    ui.strong(title);
                    ui.label(caption);
                });
            });
    }
    if settings.show_help {
        egui::Window::new("Keyboard shortcuts")
            .open(&mut settings.show_help)
            .collapsible(false)
            .fade_in(false)
            .show(&ctx, |ui| {
                egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                    for (key, what) in SHORTCUTS {
                        ui.strong(key);
                        ui.label(what);
                        ui.end_row();
                    }
                });
            });
    }
    (actions, scene)
}

/// The rudder command of a free run: the rudder slider's angle.
fn rudder_command(settings: &ViewerSettings) -> Step {
    Step {
        rudder: Some(RudderCommand::AngleDeg(settings.rudder_deg)),
        ..Default::default()
    }
}

/// The fin command that erects or folds it as the checkbox now says.
fn fin_command(settings: &ViewerSettings) -> Step {
    Step {
        dorsal: Some(if settings.dorsal_deployed {
            FinCommand::Deploy
        } else {
            FinCommand::Retract
        }),
        ..Default::default()
    }
}

/// Keyboard shortcuts (ignored while a text field has the keyboard).
fn shortcuts(ctx: &egui::Context, settings: &mut ViewerSettings, view: &LabView, actions: &mut Actions) {
    if ctx.egui_wants_keyboard_input() {
        return;
    }
    use egui::Key;
    let pressed = |k: Key| ctx.input(|i| i.key_pressed(k));
    if pressed(Key::Space) {
        settings.paused = !settings.paused;
    }
    if pressed(Key::R) {
        actions.restart = true;
    }
    const PICK_KEYS: [Key; 6] = [Key::Num1, Key::Num2, Key::Num3, Key::Num4, Key::Num5, Key::Num6];
    for (key, kind) in PICK_KEYS.into_iter().zip(crate::lab::choice::ManeuverKind::all()) {
        if pressed(key) {
            settings.choice.kind = kind;
            actions.pick = true;
        }
    }
    let limit = view.session.main.vehicle.limits.max_rudder_deg;
    for (key, delta) in [(Key::ArrowLeft, -1.0), (Key::ArrowRight, 1.0)] {
        // Every press counts, however many arrive in one frame (a slow frame on a CPU renderer).
        let presses = ctx.input(|i| i.num_presses(key));
        if presses > 0 {
            settings.rudder_deg = (settings.rudder_deg + delta * presses as f64).clamp(-limit, limit);
            actions.commands.push(rudder_command(settings));
        }
    }
    if pressed(Key::F) {
        settings.dorsal_deployed = !settings.dorsal_deployed;
        actions.commands.push(fin_command(settings));
    }
    if pressed(Key::G) {
        settings.ghost = if settings.ghost == GhostSetting::Off {
            GhostSetting::WithoutFin
        } else {
            GhostSetting::Off
        };
        actions.ghost_changed = true;
    }
    if pressed(Key::H) {
        settings.show_help = !settings.show_help;
    }
    if pressed(Key::Period) {
        settings.paused = true;
        actions.single_step = true;
    }
    if pressed(Key::Home) {
        settings.paused = true;
        actions.seek_s = Some(0.0);
    }
}
