//! The bottom panel: live plots of the vehicle and the ghost (overlaid; one legend above them, none over the
//! curves) up to the playhead, and the timeline that scrubs back through the session, pauses and single-steps.

use egui_plot::{Line, Plot, VLine};

use super::settings::ViewerSettings;
use super::{Actions, LabView, GHOST_COLOR, MAIN_COLOR};
use crate::engine::RunSample;
use crate::lab::session::LabRun;

/// A labelled quantity of a run sample.
type Series = (&'static str, fn(&RunSample) -> f64);

const SERIES: [Series; 4] = [
    ("yaw rate (deg/s)", |s| s.state.rate_rad_s.z.to_degrees()),
    ("rudder (deg)", |s| s.actual.rudder_rad.to_degrees()),
    ("heading (deg)", |s| s.state.attitude_rad.z.to_degrees()),
    ("speed (m/s)", |s| s.state.speed_m_s()),
];

const SERIES_6DOF: Series = ("depth (m)", |s| s.state.position_m.z);

/// Height of the plots panel (points).
pub const PANEL_HEIGHT: f32 = 230.0;

/// Most points drawn per line (older samples are thinned): egui's tessellation stays bounded.
pub const MAX_PLOT_POINTS: usize = 600;

fn points(run: &LabRun, t_s: f64, value: fn(&RunSample) -> f64) -> Vec<[f64; 2]> {
    let samples = run.samples_until(t_s);
    let stride = samples.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let mut out: Vec<[f64; 2]> = samples.iter().step_by(stride).map(|s| [s.time_s, value(s)]).collect();
    let now = run.sample_at(t_s);
    out.push([now.time_s, value(&now)]);
    out
}

/// The plots and the timeline.
pub fn panel(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &LabView, actions: &mut Actions) {
    let session = view.session;
    egui::Panel::bottom("plots")
        // A fixed height: plots sized from the space left would otherwise grow the panel from frame to frame.
        .exact_size(PANEL_HEIGHT)
        .resizable(false)
        .show(ui, |ui| {
            timeline(ui, settings, view, actions);
            legend(ui, session.ghost.is_some());
            let mut series: Vec<Series> = SERIES.to_vec();
            if session.maneuver.dof == crate::model::motion::Dof::Six {
                series[3] = SERIES_6DOF;
            }
            let width = (ui.available_width() / series.len() as f32 - 8.0).max(60.0);
            let height = (ui.available_height() - 24.0).max(60.0);
            ui.horizontal(|ui| {
                for (name, value) in series {
                    ui.vertical(|ui| {
                        ui.label(name);
                        Plot::new(name)
                            .width(width)
                            .height(height)
                            .allow_scroll(false)
                            .show(ui, |plot| {
                                plot.line(
                                    Line::new("vehicle", points(&session.main, session.time_s, value))
                                        .color(MAIN_COLOR),
                                );
                                if let Some(g) = &session.ghost {
                                    plot.line(Line::new("ghost", points(g, session.time_s, value)).color(GHOST_COLOR));
                                }
                                plot.vline(VLine::new("now", session.time_s).color(egui::Color32::GRAY));
                            });
                    });
                }
            });
        });
}

/// The plots' one legend, in a row of its own above them: the vehicle's colour, the ghost's, the playhead's.
fn legend(ui: &mut egui::Ui, ghost: bool) {
    ui.horizontal(|ui| {
        let entry = |ui: &mut egui::Ui, mark: &str, color: egui::Color32, name: &str| {
            ui.label(egui::RichText::new(mark).color(color).strong());
            ui.label(egui::RichText::new(name).small());
        };
        entry(ui, "——", MAIN_COLOR, "vehicle");
        if ghost {
            entry(ui, "——", GHOST_COLOR, "ghost");
        }
        entry(ui, "|", egui::Color32::GRAY, "now (the playhead)");
    });
}

fn timeline(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &LabView, actions: &mut Actions) {
    let session = view.session;
    // Its own clip rectangle: what changes every frame is then a primitive of its own, redrawn alone.
    let row = egui::vec2(ui.available_width(), ui.spacing().interact_size.y + 4.0);
    ui.allocate_ui_with_layout(row, egui::Layout::left_to_right(egui::Align::Center), |ui| {
        ui.set_clip_rect(ui.max_rect().intersect(ui.clip_rect()));
        let label = if settings.paused { "Run" } else { "Pause" };
        if ui.button(label).on_hover_text("Space").clicked() {
            settings.paused = !settings.paused;
        }
        if ui.button("Step").on_hover_text(". (one output sample)").clicked() {
            settings.paused = true;
            actions.single_step = true;
        }
        let end = session.end_time_s().max(1e-3);
        let mut t = session.time_s;
        // Room after the slider for its value and the state line (which may read "running · ends at 9.26 s (stop)").
        ui.spacing_mut().slider_width = (ui.available_width() - 330.0).max(100.0);
        // Two decimals shown, the playhead held as it is, so that a change is the user's: a slider with fixed
        // decimals stores its rounding every frame and reports it as a change, and no tolerance tells that from a
        // move (0.445 s rounds to 0.45, 0.0050000000000000044 away in binary; the browser's 0.1 ms clock puts the
        // playhead on such a midpoint every hundred frames or so, and the lab paused there).
        let r = ui.add(
            egui::Slider::new(&mut t, 0.0..=end)
                .text("t (s)")
                .custom_formatter(|v, _| format!("{v:.2}")),
        );
        if r.changed() {
            settings.paused = true;
            actions.seek_s = Some(t);
        }
        let state = if session.finished() {
            "ended"
        } else if settings.paused {
            "paused"
        } else {
            "running"
        };
        let plan = if session.open_ended {
            "open-ended".to_string()
        } else {
            format!("ends at {:.2} s ({})", end, session.main.run.ended_by.key())
        };
        ui.label(format!("{state} · {plan}"));
    });
}
