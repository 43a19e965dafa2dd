//! The egui panels of the viewer: controls, the steady-turn prediction, the force legend, the coefficient table and
//! the live plots. They edit [`settings::ViewerSettings`] and report actions; they never touch the model directly.

pub mod settings;

use egui_plot::{Line, Plot};

use crate::maneuver::live::LiveSim;
use crate::maneuver::prediction::Prediction;
use crate::model::forces::Family;
use crate::model::table::Entry;
use crate::style::family_color;
use settings::ViewerSettings;

/// What the panels show besides the settings.
pub struct PanelView<'a> {
    /// The running simulation.
    pub sim: &'a LiveSim,
    /// The latest prediction, or why there is none.
    pub prediction: &'a Result<Prediction, String>,
    /// The derived coefficients of the current vehicle.
    pub coefficients: &'a [Entry],
    /// A status line (recording saved, errors).
    pub status: &'a str,
}

/// What the user asked for this frame, besides changing settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Actions {
    /// Some setting changed.
    pub changed: bool,
    /// Restart from the straight run.
    pub reset: bool,
    /// Save the session as a rerun recording.
    pub record: bool,
}

/// A labelled metric of a steady turn.
type MetricRow = (&'static str, fn(&crate::maneuver::metrics::TurnMetrics) -> Option<f64>);

/// A labelled quantity of a live sample.
type LiveSeries = (&'static str, fn(&crate::maneuver::live::LiveSample) -> f64);

fn color32(c: [u8; 3]) -> egui::Color32 {
    egui::Color32::from_rgb(c[0], c[1], c[2])
}

/// The right-hand control panel.
pub fn control_panel(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &PanelView) -> Actions {
    let mut actions = Actions::default();
    let mut changed = false;
    egui::Panel::right("controls")
        .default_size(360.0)
        .resizable(true)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.heading("dorsal — REMUS 100");
                ui.label(format!("t = {:.1} s", view.sim.time_s));
                ui.separator();
                ui.strong("Controls");
                changed |= ui
                    .add(egui::Slider::new(&mut settings.rudder_deg, -30.0..=30.0).text("rudder (deg)"))
                    .changed();
                changed |= ui
                    .checkbox(&mut settings.dorsal_deployed, "dorsal fin erected")
                    .changed();
                ui.add_enabled_ui(settings.dorsal_deployed, |ui| {
                    changed |= ui
                        .add(egui::Slider::new(&mut settings.dorsal_angle_deg, -45.0..=45.0).text("fin angle (deg)"))
                        .changed();
                    changed |= ui
                        .add(egui::Slider::new(&mut settings.dorsal_x_m, -0.5..=0.5).text("fin x (m fwd of CG)"))
                        .changed();
                    changed |= ui
                        .add(
                            egui::Slider::new(&mut settings.dorsal_area_m2, 0.001..=0.03)
                                .logarithmic(true)
                                .text("fin area (m²)"),
                        )
                        .changed();
                });
                changed |= ui
                    .add(egui::Slider::new(&mut settings.cruise_speed_m_s, 0.5..=2.5).text("cruise speed (m/s)"))
                    .changed();
                ui.horizontal(|ui| {
                    changed |= ui.radio_value(&mut settings.six_dof, false, "3-DOF").changed();
                    changed |= ui.radio_value(&mut settings.six_dof, true, "6-DOF").changed();
                });
                ui.horizontal(|ui| {
                    let label = if settings.paused { "Run" } else { "Pause" };
                    if ui.button(label).clicked() {
                        settings.paused = !settings.paused;
                    }
                    actions.reset = ui.button("Reset").clicked();
                    actions.record = ui
                        .button("Save .rrd")
                        .on_hover_text("the session so far, as a rerun recording")
                        .clicked();
                });
                ui.add(egui::Slider::new(&mut settings.time_scale, 1.0..=20.0).text("time ×"));
                ui.checkbox(&mut settings.follow_camera, "camera follows the vehicle");
                if !view.status.is_empty() {
                    ui.label(view.status);
                }
                ui.separator();
                prediction_panel(ui, view.prediction);
                ui.separator();
                ui.strong("Force arrows");
                ui.add(
                    egui::Slider::new(&mut settings.newtons_per_m, 2.0..=50.0)
                        .logarithmic(true)
                        .text("N per m"),
                );
                for (i, family) in Family::ALL.iter().enumerate() {
                    ui.horizontal(|ui| {
                        let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
                        ui.painter().rect_filled(rect, 2.0, color32(family_color(*family)));
                        ui.checkbox(&mut settings.visible_forces[i], family.label());
                    });
                }
                ui.separator();
                egui::CollapsingHeader::new("Derived coefficients").show(ui, |ui| {
                    egui::Grid::new("coefficients").striped(true).show(ui, |ui| {
                        ui.strong("coefficient");
                        ui.strong("value");
                        ui.strong("Prestero");
                        ui.end_row();
                        for e in view.coefficients {
                            ui.label(e.key).on_hover_text(e.description);
                            ui.label(format!("{:.4} {}", e.value, e.unit));
                            ui.label(e.prestero.map_or("—".to_string(), |p| format!("{p}")));
                            ui.end_row();
                        }
                    });
                });
            });
        });
    actions.changed = changed;
    actions
}

/// The steady turn with the fin and without it, and the difference.
fn prediction_panel(ui: &mut egui::Ui, prediction: &Result<Prediction, String>) {
    ui.strong("Predicted steady turn");
    match prediction {
        Err(e) => {
            ui.colored_label(egui::Color32::LIGHT_RED, e);
        }
        Ok(p) => {
            egui::Grid::new("prediction").striped(true).show(ui, |ui| {
                ui.label("");
                ui.strong("with fin");
                ui.strong("without");
                ui.strong("Δ");
                ui.end_row();
                let rows: [MetricRow; 4] = [
                    ("radius (m)", |m| m.radius_m),
                    ("yaw rate (deg/s)", |m| Some(m.yaw_rate_deg_s)),
                    ("drift (deg)", |m| Some(m.drift_deg)),
                    ("surge (m/s)", |m| Some(m.surge_m_s)),
                ];
                for (name, metric) in rows {
                    ui.label(name);
                    let fmt = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.3}"));
                    ui.label(fmt(metric(&p.with_fin)));
                    ui.label(fmt(metric(&p.without_fin)));
                    ui.label(p.change_pct(metric).map_or("—".to_string(), |d| format!("{d:+.1} %")));
                    ui.end_row();
                }
            });
        }
    }
}

/// The bottom panel of live plots: yaw rate, drift, speed and heading against time.
pub fn plot_panel(ui: &mut egui::Ui, sim: &LiveSim) {
    egui::Panel::bottom("plots")
        .default_size(190.0)
        .resizable(true)
        .show(ui, |ui| {
            let series: [LiveSeries; 4] = [
                ("yaw rate (deg/s)", |s| s.state.rate_rad_s.z.to_degrees()),
                ("drift (deg)", |s| s.state.drift_rad().to_degrees()),
                ("speed (m/s)", |s| s.state.speed_m_s()),
                ("heading (deg)", |s| s.state.attitude_rad.z.to_degrees()),
            ];
            let width = (ui.available_width() / 4.0 - 8.0).max(60.0);
            let height = (ui.available_height() - 24.0).max(60.0);
            ui.horizontal(|ui| {
                for (name, value) in series {
                    ui.vertical(|ui| {
                        ui.label(name);
                        let points: Vec<[f64; 2]> = sim.history.iter().map(|s| [s.time_s, value(s)]).collect();
                        Plot::new(name)
                            .width(width)
                            .height(height)
                            .allow_scroll(false)
                            .show(ui, |plot| {
                                plot.line(Line::new(name, points));
                            });
                    });
                }
            });
        });
}
