//! The instruments over the scene: in 6-DOF the depth readout, roll and pitch indicators and setpoints; in a
//! current or on a mission, the current, the crab angle and the cross-track error.

use super::view::LabView;
use dorsal_core::format::{fixed, signed};
use dorsal_lab::lab::session::LabRun;

/// Draws the instruments at the scene's top right (6-DOF runs, runs in a current, missions).
pub fn overlay(ctx: &egui::Context, view: &LabView, scene: egui::Rect) {
    let session = view.session;
    let six_dof = session.maneuver.dof == dorsal_core::model::motion::Dof::Six;
    let ocean = session.maneuver.current.is_some() || session.maneuver.mission().is_some();
    if !six_dof && !ocean {
        return;
    }
    egui::Area::new(egui::Id::unique("instruments"))
        .fixed_pos(scene.right_top() + egui::vec2(-190.0, 8.0))
        .fade_in(false)
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.set_width(170.0);
                if ocean {
                    ocean_readout(ui, &session.main, session.time_s);
                }
                if six_dof {
                    attitude(ui, &session.main, session.time_s);
                }
            });
        });
}

/// The current at the vehicle (speed and the direction it flows toward), the crab angle and, on a mission, the leg
/// and the cross-track error.
fn ocean_readout(ui: &mut egui::Ui, run: &LabRun, t_s: f64) {
    let c = run.current_at(t_s);
    let speed = c.xy().norm();
    if speed > 1e-9 || c.z.abs() > 1e-9 {
        let toward = c.y.atan2(c.x).to_degrees().rem_euclid(360.0);
        ui.strong(format!("current {} m/s toward {toward:03.0}°", fixed(speed, 2)));
        if c.z.abs() > 1e-9 {
            ui.label(format!("vertical {} m/s (down +)", signed(c.z, 2)));
        }
        let sample = run.sample_at(t_s);
        ui.label(format!("crab {}°", signed(run.run().crab_rad(&sample).to_degrees(), 1)));
    } else if run.maneuver().current.is_some() {
        ui.strong("current 0.00 m/s");
    }
    if let (Some(p), Some((waypoints, _))) = (run.track_at(t_s), run.maneuver().mission()) {
        ui.label(format!("leg {} of {}", p.leg + 1, waypoints.len() - 1));
        ui.strong(format!("cross-track {} m", signed(p.errors.cross_m, 2)));
    }
}

/// The depth readout, the roll and pitch indicator and the setpoints (6-DOF).
fn attitude(ui: &mut egui::Ui, run: &LabRun, t_s: f64) {
    let s = run.sample_at(t_s);
    ui.strong(format!("depth {} m", fixed(s.state.position_m.z, 2)));
    if let Some(d) = s.setpoints.depth_m {
        ui.label(format!("setpoint {} m", fixed(d, 1)));
    }
    let (roll, pitch) = (s.state.attitude_rad.x, s.state.attitude_rad.y);
    ui.label(format!(
        "roll {}°   pitch {}°",
        signed(roll.to_degrees(), 1),
        signed(pitch.to_degrees(), 1)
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
        ui.label(format!("heading setpoint {}°", fixed(h.to_degrees(), 1)));
    }
}
