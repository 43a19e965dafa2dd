//! The stability window: the sway–yaw eigenvalues of the vehicle bare and with its fin in the complex plane,
//! the criterion C′ and its verdict, the neutral point and Nomoto's K and T, from [`dorsal_core::analysis::stability`]
//! (recomputed when the vehicle changes).

use dorsal_core::format::{fixed, signed, significant};
use egui_plot::{Plot, Points, VLine};

use super::view::{LabView, GHOST_COLOR, MAIN_COLOR};
use dorsal_core::analysis::stability::Stability;

/// The window's width (points).
pub(super) const WIDTH: f32 = 330.0;

/// The window, at the bottom right of the scene (below the 6-DOF instruments, right of the vehicle at the centre).
pub fn window(ctx: &egui::Context, view: &LabView, scene: egui::Rect) {
    egui::Window::new("Straight-line stability (sway–yaw)")
        .default_pos(scene.right_bottom() + egui::vec2(-WIDTH - 10.0, -330.0))
        .default_width(WIDTH)
        .fade_in(false)
        .show(ctx, |ui| {
            let pair = &view.session.stability;
            let fraction = view.session.main.sample_at(view.session.time_s).fin_fraction;
            let points = |s: &Result<Stability, dorsal_core::analysis::trim::TrimError>| -> Vec<[f64; 2]> {
                s.as_ref()
                    .map(|s| s.horizontal.eigenvalues.iter().map(|l| [l.re, l.im]).collect())
                    .unwrap_or_default()
            };
            Plot::new("eigenvalues")
                .height(80.0)
                .include_x(0.0)
                .include_y(-0.5)
                .include_y(0.5)
                .allow_scroll(false)
                .show(ui, |plot| {
                    plot.vline(VLine::new("Re = 0", 0.0).color(egui::Color32::DARK_GRAY));
                    plot.points(Points::new("bare", points(&pair.bare)).radius(5.0).color(GHOST_COLOR));
                    plot.points(
                        Points::new("fin erected", points(&pair.finned))
                            .radius(4.0)
                            .color(MAIN_COLOR),
                    );
                });
            // The legend below the plot, not over its points.
            ui.horizontal(|ui| {
                ui.label(egui::RichText::new("bare").color(GHOST_COLOR).small());
                ui.label(egui::RichText::new("fin erected").color(MAIN_COLOR).small());
                ui.label(egui::RichText::new("| Re = 0").color(egui::Color32::GRAY).small());
            });
            egui::Grid::new("stability").striped(true).show(ui, |ui| {
                ui.label("");
                ui.strong("bare");
                ui.strong("fin erected");
                ui.end_row();
                type Row = (&'static str, fn(&Stability) -> String);
                let rows: [Row; 6] = [
                    ("λ slow, fast (1/s)", |s| {
                        let [a, b] = s.horizontal.eigenvalues;
                        format!("{}, {}", fixed(a.re, 4), fixed(b.re, 3))
                    }),
                    ("C' = Y'v N'r - N'v Y'r", |s| significant(s.horizontal.criterion, 4)),
                    ("verdict", |s| {
                        if s.horizontal.criterion > 0.0 {
                            "stable"
                        } else {
                            "UNSTABLE"
                        }
                        .to_string()
                    }),
                    ("neutral point x (m)", |s| signed(s.horizontal.neutral_point_x_m, 3)),
                    ("Nomoto K (1/s)", |s| fixed(s.horizontal.nomoto_k_per_s, 2)),
                    ("Nomoto T (s)", |s| {
                        let [t1, t2, t3] = s.horizontal.nomoto_t1_t2_t3_s;
                        fixed(t1 + t2 - t3, 2)
                    }),
                ];
                for (name, f) in rows {
                    ui.label(name);
                    for s in [&pair.bare, &pair.finned] {
                        ui.label(s.as_ref().map_or_else(|e| e.to_string(), f));
                    }
                    ui.end_row();
                }
            });
            ui.label(
                egui::RichText::new(format!(
                    "shown: {} (the fin is {:.0} % erected)",
                    if fraction >= 0.5 { "fin erected" } else { "bare" },
                    100.0 * fraction
                ))
                .small()
                .weak(),
            );
        });
}
