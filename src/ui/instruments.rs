//! The 6-DOF instruments over the scene: depth readout, roll and pitch indicators, setpoints.

use super::LabView;

/// Draws the instruments at the scene's top right (6-DOF runs only).
pub fn overlay(ctx: &egui::Context, view: &LabView, scene: egui::Rect) {
    let session = view.session;
    if session.maneuver.dof != crate::model::motion::Dof::Six {
        return;
    }
    let s = session.main.sample_at(session.time_s);
    egui::Area::new(egui::Id::unique("instruments"))
        .fixed_pos(scene.right_top() + egui::vec2(-190.0, 8.0))
        .fade_in(false)
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.set_width(170.0);
                ui.strong(format!("depth {:.2} m", s.state.position_m.z));
                if let Some(d) = s.setpoints.depth_m {
                    ui.label(format!("setpoint {d:.1} m"));
                }
                let (roll, pitch) = (s.state.attitude_rad.x, s.state.attitude_rad.y);
                ui.label(format!(
                    "roll {:+.1}°   pitch {:+.1}°",
                    roll.to_degrees(),
                    pitch.to_degrees()
                ));
                // An attitude indicator: the horizon line tilts with roll and moves with pitch.
                let (response, painter) = ui.allocate_painter(egui::vec2(160.0, 80.0), egui::Sense::hover());
                let r = response.rect;
                painter.rect_filled(r, 4.0, egui::Color32::from_rgb(10, 30, 50));
                let c = r.center() + egui::vec2(0.0, (pitch.to_degrees() as f32 * 2.0).clamp(-38.0, 38.0));
                let d = egui::vec2(70.0 * (roll as f32).cos(), -70.0 * (roll as f32).sin());
                painter.line_segment([c - d, c + d], egui::Stroke::new(2.0, egui::Color32::LIGHT_BLUE));
                painter.line_segment(
                    [r.center() - egui::vec2(20.0, 0.0), r.center() + egui::vec2(20.0, 0.0)],
                    egui::Stroke::new(2.0, egui::Color32::YELLOW),
                );
                if let Some(h) = s.setpoints.heading_rad {
                    ui.label(format!("heading setpoint {:.1}°", h.to_degrees()));
                }
            });
        });
}
