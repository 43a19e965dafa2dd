//! The right-hand panel: vehicle and maneuver pickers with their parameters, the free run's commands, the fin,
//! the ghost, the metrics of the running maneuver, the steady-turn prediction, the force legend and the
//! coefficient table.

use super::settings::{GhostSetting, ViewerSettings};
use super::view::{color32, fin_command, rudder_command, slider, Actions, LabView};
use dorsal_core::engine::program::Step;
use dorsal_core::engine::program::{PlaneCommand, RudderCommand};
use dorsal_core::format;
use dorsal_core::maneuvers::Standard;
use dorsal_core::model::forces::Family;
use dorsal_core::model::vehicle::PRESET_NAMES;
use dorsal_lab::lab::choice::{ManeuverChoice, ManeuverKind};
use dorsal_lab::lab::fin_editor::{AREA_BOUNDS_M2, SPAN_BOUNDS_M, SWEEP_BOUNDS_DEG, X_BOUNDS_M};
use dorsal_lab::lab::prediction::Prediction;
use dorsal_outputs::style::family_color;

/// A labelled metric of a steady turn.
type MetricRow = (
    &'static str,
    fn(&dorsal_core::maneuvers::turn_metrics::TurnMetrics) -> Option<f64>,
);

/// The right-hand control panel.
pub fn panel(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &LabView, actions: &mut Actions) {
    egui::Panel::right("controls")
        .default_size(370.0)
        .resizable(true)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.heading("dorsal — maneuvering lab");
                vehicle_picker(ui, view, actions);
                ui.separator();
                maneuver_picker(ui, settings, view, actions);
                ui.separator();
                commands(ui, settings, view, actions);
                ui.separator();
                fin_and_ghost(ui, settings, actions);
                ui.separator();
                ui.horizontal_wrapped(|ui| {
                    if view.platform.recordings {
                        actions.record = ui
                            .button("Save .rrd")
                            .on_hover_text("the session (vehicle, ghost, maneuver) as a rerun recording")
                            .clicked();
                    }
                    actions.save_csv = ui
                        .button("Save CSV")
                        .on_hover_text("the vehicle's time history up to the playhead (as `dorsal run --csv`)")
                        .clicked();
                    actions.save_maneuver = ui
                        .button("Save maneuver")
                        .on_hover_text("the program so far, as a maneuver file for `dorsal run`")
                        .clicked();
                    actions.screenshot = ui.button("Screenshot").clicked();
                });
                ui.add(
                    slider(&mut settings.time_scale, 0.1..=20.0)
                        .logarithmic(true)
                        .text("time ×"),
                );
                ui.checkbox(&mut settings.follow_camera, "camera follows the vehicle");
                ui.horizontal(|ui| {
                    ui.checkbox(&mut settings.show_free_body, "free-body diagram");
                    ui.checkbox(&mut settings.show_stability, "stability");
                    ui.checkbox(&mut settings.show_tank, "towing tank");
                    ui.checkbox(&mut settings.show_help, "help (H)");
                });
                if !view.status.is_empty() {
                    ui.colored_label(egui::Color32::LIGHT_YELLOW, view.status);
                }
                ui.separator();
                metrics(ui, view);
                ui.separator();
                prediction_panel(ui, view.prediction);
                ui.separator();
                force_legend(ui, settings, view, actions);
                ui.separator();
                egui::CollapsingHeader::new("Derived coefficients").show(ui, |ui| {
                    egui::Grid::new("coefficients").striped(true).show(ui, |ui| {
                        ui.strong("coefficient");
                        ui.strong("value");
                        ui.strong("Prestero");
                        ui.end_row();
                        for e in view.coefficients {
                            ui.label(e.key).on_hover_text(e.description);
                            ui.label(format::with_unit(Some(e.value), 4, e.unit));
                            ui.label(e.prestero.map_or(format::UNDEFINED.to_string(), |p| format!("{p}")));
                            ui.end_row();
                        }
                    });
                });
                sea(ui, settings, actions);
            });
        });
}

fn vehicle_picker(ui: &mut egui::Ui, view: &LabView, actions: &mut Actions) {
    ui.horizontal(|ui| {
        ui.label("vehicle");
        egui::ComboBox::from_id_salt("vehicle")
            .selected_text(view.vehicle_name)
            .width(230.0)
            .show_ui(ui, |ui| {
                for name in PRESET_NAMES {
                    if ui.selectable_label(view.vehicle_name == name, name).clicked() {
                        actions.preset = Some(name.to_string());
                    }
                }
            });
    });
    if !view.platform.paths {
        actions.open_picker = ui
            .button("Open file…")
            .on_hover_text("a vehicle, maneuver or scenario .toml (or drop one on the page)")
            .clicked();
        return;
    }
    let id = egui::Id::unique("open path");
    let mut path: String = ui.data_mut(|d| d.get_temp(id).unwrap_or_default());
    ui.horizontal(|ui| {
        ui.add(
            egui::TextEdit::singleline(&mut path)
                .hint_text("vehicle, maneuver or scenario .toml")
                .desired_width(230.0),
        );
        if ui
            .button("Open")
            .on_hover_text("or drop a .toml file on the window")
            .clicked()
            && !path.trim().is_empty()
        {
            actions.open_path = Some(path.trim().into());
        }
    });
    ui.data_mut(|d| d.insert_temp(id, path));
}

fn maneuver_picker(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &LabView, actions: &mut Actions) {
    let c: &mut ManeuverChoice = &mut settings.choice;
    ui.horizontal(|ui| {
        ui.strong("Maneuver");
        let before = c.kind;
        egui::ComboBox::from_id_salt("maneuver")
            .selected_text(view.running.as_deref().unwrap_or(c.kind.key()))
            .show_ui(ui, |ui| {
                for k in ManeuverKind::all() {
                    ui.selectable_value(&mut c.kind, k, k.key());
                }
            });
        actions.pick |= c.kind != before;
        egui::ComboBox::from_id_salt("scenarios")
            .selected_text("Scenarios…")
            .width(120.0)
            .show_ui(ui, |ui| {
                for (i, s) in view.scenarios.iter().enumerate() {
                    if ui.selectable_label(false, &s.title).on_hover_text(&s.caption).clicked() {
                        actions.scenario = Some(i);
                    }
                }
            });
    });
    ui.horizontal(|ui| {
        let depth_change = matches!(c.standard(), Some(Standard::DepthChange(_)));
        // A scenario, a mission or a file shows its own DOF (picking one switches back to the picker's maneuver).
        let mut six = match view.running {
            Some(_) => view.session.maneuver.dof() == dorsal_core::model::motion::Dof::Six,
            None => c.six_dof || depth_change,
        };
        let chosen = six;
        ui.add_enabled_ui(!depth_change, |ui| {
            actions.pick |= ui.radio_value(&mut six, false, "3-DOF").changed();
            actions.pick |= ui.radio_value(&mut six, true, "6-DOF").changed();
        });
        if !depth_change && six != chosen {
            c.six_dof = six;
        }
        actions.restart |= ui.button("Restart (R)").clicked();
    });
    ui.label(egui::RichText::new(&view.session.maneuver.name).italics());
    // The picked maneuver's parameters, as the catalogue describes its sliders; a new run starts when a drag
    // ends (or a value is typed), not at every step of the drag.
    let mut changed = false;
    if let Some(standard) = c.standard_mut() {
        for (i, parameter) in standard.sliders().into_iter().enumerate() {
            let mut value = parameter.value;
            let r = ui.add(slider(&mut value, parameter.range).text(parameter.label));
            if r.changed() {
                standard.set_slider(i, value);
            }
            changed |= r.drag_stopped() || (r.changed() && !r.dragged());
        }
    }
    actions.pick |= changed;
}

/// The sea the picked maneuver runs in, a regular wave (a file or a lesson brings its own); folded, at the panel's
/// foot, so that it moves nothing above it.
fn sea(ui: &mut egui::Ui, settings: &mut ViewerSettings, actions: &mut Actions) {
    egui::CollapsingHeader::new("Sea (regular waves)")
        .id_salt("sea")
        .show(ui, |ui| {
            let sea = &mut settings.sea;
            for (value, range, label) in [
                (&mut sea.height_m, 0.0..=3.0, "height (m, 0: calm)"),
                (&mut sea.period_s, 2.0..=16.0, "period (s)"),
                (&mut sea.direction_deg, 0.0..=359.0, "toward (deg)"),
            ] {
                let r = ui.add(slider(value, range).text(label));
                actions.pick |= r.drag_stopped() || (r.changed() && !r.dragged());
            }
        });
}

fn commands(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &LabView, actions: &mut Actions) {
    ui.strong("Commands (at the playhead)");
    let limit = view.session.main.vehicle().limits.max_rudder_deg;
    if ui
        .add(slider(&mut settings.rudder_deg, -limit..=limit).text("rudder (deg)"))
        .changed()
    {
        actions.commands.push(rudder_command(settings));
    }
    if view.session.maneuver.dof == dorsal_core::model::motion::Dof::Six {
        if ui
            .add(slider(&mut settings.heading_setpoint_deg, -180.0..=180.0).text("heading setpoint (deg)"))
            .on_hover_text("the heading autopilot steers to it (the rudder slider takes over again)")
            .changed()
        {
            actions.commands.push(Step {
                rudder: Some(RudderCommand::HeadingDeg(settings.heading_setpoint_deg)),
                ..Default::default()
            });
        }
        if ui
            .add(slider(&mut settings.depth_setpoint_m, 1.0..=100.0).text("depth setpoint (m)"))
            .changed()
        {
            actions.commands.push(Step {
                plane: Some(PlaneCommand::DepthM(settings.depth_setpoint_m)),
                ..Default::default()
            });
        }
    }
}

fn fin_and_ghost(ui: &mut egui::Ui, settings: &mut ViewerSettings, actions: &mut Actions) {
    ui.strong("Dorsal fin");
    if ui.checkbox(&mut settings.dorsal_deployed, "erected (F)").changed() {
        actions.commands.push(fin_command(settings));
    }
    if ui
        .add(slider(&mut settings.dorsal_angle_deg, -45.0..=45.0).text("fin angle (deg)"))
        .on_hover_text("a command: the fin turns to it at the playhead")
        .changed()
    {
        actions.commands.push(Step {
            dorsal_angle_deg: Some(settings.dorsal_angle_deg),
            ..Default::default()
        });
    }
    let geometry = "the vehicle's geometry: the run so far is simulated again with it";
    actions.vehicle_changed |= ui
        .add(slider(&mut settings.dorsal_x_m, range(X_BOUNDS_M)).text("fin x (m fwd of CG)"))
        .on_hover_text(geometry)
        .changed();
    actions.vehicle_changed |= ui
        .add(
            slider(&mut settings.dorsal_area_m2, range(AREA_BOUNDS_M2))
                .logarithmic(true)
                .text("fin area (m²)"),
        )
        .on_hover_text(geometry)
        .changed();
    ui.collapsing("Planform and the anal fin", |ui| {
        actions.vehicle_changed |= ui
            .add(slider(&mut settings.dorsal_span_m, range(SPAN_BOUNDS_M)).text("fin span (m)"))
            .on_hover_text("at the fin's area: a taller fin is narrower (a larger aspect ratio 2b²/S, more lift)")
            .changed();
        actions.vehicle_changed |= ui
            .add(slider(&mut settings.dorsal_taper, 0.0..=1.0).text("taper (tip / root chord)"))
            .on_hover_text(geometry)
            .changed();
        actions.vehicle_changed |= ui
            .add(slider(&mut settings.dorsal_sweep_deg, range(SWEEP_BOUNDS_DEG)).text("sweep (deg)"))
            .on_hover_text("the quarter chord's sweep: the force moves aft, the lift slope falls")
            .changed();
        actions.vehicle_changed |= ui
            .checkbox(&mut settings.ventral_pair, "anal fin below, linked (the tuna's pair)")
            .on_hover_text("a copy of the dorsal fin below the hull: the same side force, the opposite roll moment")
            .changed();
        ui.checkbox(&mut settings.show_fin_editor, "the fin on the hull (drag its corners)");
        ui.checkbox(&mut settings.show_design, "the fin designer (its window)");
    });
    actions.vehicle_changed |= ui
        .add(slider(&mut settings.cruise_speed_m_s, 0.5..=2.5).text("cruise speed (m/s)"))
        .on_hover_text(geometry)
        .changed();
    ui.horizontal(|ui| {
        ui.strong("Ghost (G)");
        for (value, label) in [
            (GhostSetting::Off, "off"),
            (GhostSetting::WithoutFin, "without fin"),
            (GhostSetting::OtherFin, "other fin"),
        ] {
            actions.ghost_changed |= ui.radio_value(&mut settings.ghost, value, label).changed();
        }
    });
    if settings.ghost == GhostSetting::OtherFin {
        let [x, area, angle] = &mut settings.ghost_fin;
        actions.ghost_changed |= ui.add(slider(x, range(X_BOUNDS_M)).text("ghost fin x (m)")).changed();
        actions.ghost_changed |= ui
            .add(
                slider(area, range(AREA_BOUNDS_M2))
                    .logarithmic(true)
                    .text("ghost fin area (m²)"),
            )
            .changed();
        actions.ghost_changed |= ui
            .add(slider(angle, -45.0..=45.0).text("ghost fin angle (deg)"))
            .changed();
    }
}

/// A slider's range from the fin editor's bounds (one set for the sliders and the editor's handles).
fn range((min, max): (f64, f64)) -> std::ops::RangeInclusive<f64> {
    min..=max
}

fn metrics(ui: &mut egui::Ui, view: &LabView) {
    ui.strong("Metrics so far");
    egui::Grid::new("metrics").striped(true).show(ui, |ui| {
        for (name, value) in view.metrics {
            ui.label(name);
            ui.label(value.as_deref().unwrap_or("…"));
            ui.end_row();
        }
    });
}

/// The steady turn with the fin and without it, and the difference.
fn prediction_panel(ui: &mut egui::Ui, prediction: &Result<Prediction, dorsal_lab::lab::prediction::PredictionError>) {
    ui.strong("Predicted steady turn at this rudder");
    match prediction {
        Err(e) => {
            ui.colored_label(egui::Color32::LIGHT_RED, e.to_string());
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
                    ui.label(format::with_unit(metric(&p.with_fin), 3, ""));
                    ui.label(format::with_unit(metric(&p.without_fin), 3, ""));
                    // Against what the row shows (3 decimals): a change from a zero it shows is undefined.
                    let change = p.change_pct(metric, 5e-4);
                    ui.label(change.map_or(format::UNDEFINED.to_string(), |d| format!("{} %", format::signed(d, 1))));
                    ui.end_row();
                }
            });
        }
    }
}

fn force_legend(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &LabView, actions: &mut Actions) {
    ui.strong("Force arrows");
    ui.add(
        slider(&mut settings.newtons_per_m, 2.0..=50.0)
            .logarithmic(true)
            .text("N per m"),
    );
    for (i, family) in Family::ALL.iter().enumerate() {
        if *family == Family::VentralFin && view.session.main.vehicle().ventral_fin.is_none() {
            continue;
        }
        let row = ui.horizontal(|ui| {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
            ui.painter().rect_filled(rect, 2.0, color32(family_color(*family)));
            let label = if view.hovered == Some(*family) {
                egui::RichText::new(family.label()).strong().underline()
            } else {
                egui::RichText::new(family.label())
            };
            ui.checkbox(&mut settings.visible_forces[i], label)
        });
        if row.response.hovered() || row.inner.hovered() {
            actions.hovered = Some(*family);
        }
        if view.hovered == Some(*family) {
            ui.label(egui::RichText::new(family.explanation()).small().weak());
        }
    }
}
