//! The egui panels of the viewer lab: controls and the maneuver picker, live plots with the timeline, the
//! free-body diagram, the stability panel, the towing tank, the 6-DOF instruments and the shortcuts. They edit
//! [`settings::ViewerSettings`] and report [`Actions`]; they never touch the session or the model directly.

mod controls;
pub mod fonts;
mod free_body;
pub use free_body::{diagram_rect, label_rects};
mod design;
mod fin_editor;
pub use fin_editor::handle_positions;
mod instruments;
mod plots;
pub mod settings;
mod stability;
mod tank;
mod view;

use settings::{GhostSetting, ViewerSettings};
use view::{fin_command, rudder_command};
pub use view::{Actions, LabView, Platform};

/// The number keys that pick the picker's maneuvers, in its order (the free run, then the catalogue's).
pub const PICK_KEYS: [egui::Key; 9] = {
    use egui::Key::*;
    [Num1, Num2, Num3, Num4, Num5, Num6, Num7, Num8, Num9]
};

/// The keyboard shortcuts, as the help window lists them.
pub const SHORTCUTS: [(&str, &str); 10] = [
    ("Space", "pause / run"),
    (
        "1 – 7",
        "pick free run, turn, zig-zag, pull-out, spiral, depth change, survey (the picker's order)",
    ),
    ("R", "restart the maneuver"),
    ("← / →", "rudder 1° to port / starboard (a command at the playhead)"),
    ("F", "erect / fold the dorsal fin"),
    ("G", "ghost on / off (the vehicle without its fin)"),
    (".", "one step (paused)"),
    ("Home", "back to t = 0 (paused)"),
    ("H", "this help"),
    ("drag / wheel", "orbit / zoom the camera"),
];

/// The widest a scenario's caption is (points).
const CAPTION_WIDTH: f32 = 520.0;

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
    if settings.show_tank {
        tank::window(&ctx, settings, view, scene, &mut actions);
    }
    if settings.show_design {
        design::window(&ctx, settings, view, scene, &mut actions);
    }
    if settings.show_fin_editor {
        fin_editor::window(&ctx, settings, view, scene, &mut actions);
    }
    instruments::overlay(&ctx, view, scene);
    if let Some((title, caption)) = view.caption {
        // Docked at the scene's bottom left, below the free-body diagram and left of the stability window (at the
        // bottom right), so that it covers neither at 1280×720.
        let beside = if settings.show_stability {
            stability::WIDTH + 10.0
        } else {
            0.0
        };
        let width = (scene.width() - beside - 40.0).clamp(240.0, CAPTION_WIDTH);
        egui::Area::new(egui::Id::unique("caption"))
            .pivot(egui::Align2::LEFT_BOTTOM)
            .fixed_pos(scene.left_bottom() + egui::vec2(8.0, -8.0))
            .fade_in(false)
            .show(&ctx, |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.set_max_width(width);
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
    for (key, kind) in PICK_KEYS.into_iter().zip(dorsal_lab::lab::choice::ManeuverKind::all()) {
        if pressed(key) {
            settings.choice.kind = kind;
            actions.pick = true;
        }
    }
    let limit = view.session.main.vehicle().limits.max_rudder_deg;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_maneuver_in_the_picker_has_a_number_key_and_the_help_says_so() {
        let kinds = dorsal_lab::lab::choice::ManeuverKind::all();
        assert!(
            PICK_KEYS.len() >= kinds.len(),
            "{} kinds, {} keys",
            kinds.len(),
            PICK_KEYS.len()
        );
        let (keys, what) = SHORTCUTS[1];
        assert_eq!(keys, format!("1 – {}", kinds.len()));
        assert_eq!(what.matches(", ").count() + 1, kinds.len(), "{what}");
    }
}
