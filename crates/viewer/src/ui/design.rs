//! The fin designer's window: the Pareto front of the turn's radius against the straight run's drag over the
//! dorsal fin's x and angle (`dorsal_lab::lab::design`); a click on a design loads it (the fin's x and angle), and
//! the run, the prediction and the stability window follow.

use dorsal_core::format::fixed;
use egui_plot::{Plot, PlotPoints, Points};

use super::settings::ViewerSettings;
use super::view::{Actions, LabView, GHOST_COLOR, MAIN_COLOR};

/// The window's width (points).
const WIDTH: f32 = 340.0;

/// The window, at the right of the scene below the stability window.
pub fn window(
    ctx: &egui::Context,
    settings: &mut ViewerSettings,
    view: &LabView,
    scene: egui::Rect,
    actions: &mut Actions,
) {
    let mut open = settings.show_design;
    egui::Window::new("Fin designer")
        .open(&mut open)
        .default_pos(scene.right_top() + egui::vec2(-WIDTH - 8.0, 330.0))
        .default_width(WIDTH)
        .fade_in(false)
        .show(ctx, |ui| {
            let rudder = if settings.rudder_deg.abs() >= 1.0 {
                settings.rudder_deg
            } else {
                15.0
            };
            if ui
                .button(format!("design: the tightest {}° turn against drag", fixed(rudder, 0)))
                .on_hover_text("varies the dorsal fin's x and angle (Nelder–Mead, dorsal design); the planform stays")
                .clicked()
            {
                actions.design_rudder_deg = Some(rudder);
            }
            match view.design {
                None => {
                    ui.label("no design yet");
                }
                Some(Err(e)) => {
                    ui.label(e.as_str());
                }
                Some(Ok(front)) => {
                    let points: Vec<[f64; 2]> =
                        front.points.iter().map(|p| [p.drag_increase_pct, p.radius_m]).collect();
                    let response = Plot::new("design front")
                        .height(180.0)
                        .x_axis_label("straight-run drag increase (%)")
                        .y_axis_label("radius (m)")
                        .allow_drag(false)
                        .allow_zoom(false)
                        .allow_scroll(false)
                        .show(ui, |plot| {
                            plot.points(
                                Points::new("front", PlotPoints::from(points))
                                    .radius(3.0)
                                    .color(MAIN_COLOR),
                            );
                            plot.points(
                                Points::new("bare", PlotPoints::from(vec![[0.0, front.bare_radius_m]]))
                                    .radius(4.0)
                                    .color(GHOST_COLOR),
                            );
                            plot.pointer_coordinate()
                        });
                    if response.response.clicked() {
                        if let Some(at) = response.inner {
                            if let Some(p) = dorsal_lab::lab::design::nearest(front, at.x, at.y) {
                                settings.dorsal_x_m = p.x_m;
                                settings.dorsal_angle_deg = p.angle_deg;
                                settings.dorsal_deployed = true;
                                actions.vehicle_changed = true;
                            }
                        }
                    }
                    ui.label(
                        egui::RichText::new(format!(
                            "{} designs of {} runs at {}° rudder; click one to load its fin",
                            front.points.len(),
                            front.runs,
                            fixed(front.rudder_deg, 0)
                        ))
                        .small()
                        .weak(),
                    );
                }
            }
        });
    settings.show_design = open;
}
