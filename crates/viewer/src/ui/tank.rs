//! The towing tank's window: the hull on its carriage doing a PMM test (plan view for sway and yaw, side view for
//! heave and pitch), the dynamometer's trace as the playhead plays through the test's cycles with the first harmonic
//! fitted to what it has read so far, the derivatives so estimated beside the whole test's and the model's
//! ([`dorsal_lab::lab::tank`]), and the identification of the session's own run beside the linear model's.

use dorsal_core::format::{fixed, significant};
use dorsal_core::tank::{TankReport, TankTest};
use dorsal_lab::lab::tank::{duration_s, estimate_so_far, load_rows, PMM_TESTS};
use egui_plot::{Line, Plot, VLine};

use super::settings::ViewerSettings;
use super::view::{Actions, LabView, GHOST_COLOR, MAIN_COLOR};

/// The window's width (points).
const WIDTH: f32 = 360.0;

/// The drawing's height (points) and the excursion drawn for the test's amplitude (points).
const DRAWING_HEIGHT: f32 = 70.0;
const DRAWN_AMPLITUDE: f32 = 18.0;

/// The window, at the left of the scene below the free-body diagram (the stability window is at the right).
pub fn window(
    ctx: &egui::Context,
    settings: &mut ViewerSettings,
    view: &LabView,
    scene: egui::Rect,
    actions: &mut Actions,
) {
    egui::Window::new("Towing tank (PMM)")
        .open(&mut settings.show_tank)
        .default_pos(scene.left_top() + egui::vec2(8.0, 310.0))
        .default_width(WIDTH)
        .fade_in(false)
        .show(ctx, |ui| {
            egui::ComboBox::from_id_salt("tank test")
                .selected_text(settings.tank_test.description())
                .width(WIDTH - 20.0)
                .show_ui(ui, |ui| {
                    for test in PMM_TESTS {
                        ui.selectable_value(&mut settings.tank_test, test, test.description());
                    }
                });
            let session = view.session;
            let fraction = session.main.sample_at(session.time_s).fin_fraction;
            match session.tank.current(settings.tank_test, fraction) {
                Ok(report) => test_view(ui, settings.tank_test, report, session.time_s),
                Err(e) => {
                    ui.label(e.to_string());
                }
            }
            ui.label(
                egui::RichText::new(format!(
                    "the vehicle {} (the fin {:.0} % erected); the carriage at {} m/s",
                    if fraction >= 0.5 { "with its fin" } else { "bare" },
                    100.0 * fraction,
                    fixed(session.main.models().nearest(fraction).steady_speed_m_s(), 3)
                ))
                .small()
                .weak(),
            );
            ui.separator();
            identification_view(ui, view, actions);
        });
}

/// The carriage, the trace and the derivatives of one test at the playhead (its cycles replayed in a loop).
fn test_view(ui: &mut egui::Ui, test: TankTest, report: &TankReport, playhead_s: f64) {
    let period = duration_s(report);
    let t = if period > 0.0 { playhead_s % period } else { 0.0 };
    let frequency = report.frequency_hz.unwrap_or(0.0);
    let phase = std::f64::consts::TAU * frequency * t;
    carriage(ui, test, phase);
    let [force_row, moment_row] = load_rows(test);
    let estimate = estimate_so_far(report, test, t);
    let read: Vec<[f64; 2]> = report
        .readings
        .iter()
        .filter(|r| r.time_s <= t)
        .map(|r| [r.time_s, r.loads[force_row]])
        .collect();
    let whole: Vec<[f64; 2]> = report.readings.iter().map(|r| [r.time_s, r.loads[force_row]]).collect();
    let harmonic = estimate.map(|[(damping, mass), _]| -> Vec<[f64; 2]> {
        // The fitted force: damping·V·cos ωt − mass·V·ω·sin ωt (the constant left out: the carriage's trim load).
        let (velocity, omega) = velocity_amplitude(test, report);
        report
            .readings
            .iter()
            .map(|r| {
                [
                    r.time_s,
                    damping * velocity * r.condition.cos() - mass * velocity * omega * r.condition.sin(),
                ]
            })
            .collect()
    });
    let force_name = if test.is_vertical() { "Z (N)" } else { "Y (N)" };
    Plot::new("tank trace")
        .height(110.0)
        .allow_scroll(false)
        .allow_drag(false)
        .show(ui, |plot| {
            plot.line(Line::new("whole test", whole).color(egui::Color32::from_gray(70)));
            plot.line(Line::new(force_name, read).color(MAIN_COLOR));
            if let Some(h) = harmonic {
                plot.line(
                    Line::new("first harmonic so far", h)
                        .color(GHOST_COLOR)
                        .style(egui_plot::LineStyle::dashed_loose()),
                );
            }
            plot.vline(VLine::new("now", t).color(egui::Color32::GRAY));
        });
    ui.horizontal(|ui| {
        ui.label(
            egui::RichText::new(format!("read {force_name} so far"))
                .color(MAIN_COLOR)
                .small(),
        );
        ui.label(egui::RichText::new("first harmonic so far").color(GHOST_COLOR).small());
        ui.label(egui::RichText::new(format!("t = {} s of {}", fixed(t, 1), fixed(period, 0))).small());
    });
    // The report's derivatives (BTreeMap order: the moment's before the force's), the estimate so far beside each.
    let names: Vec<&str> = report.derivatives.keys().copied().collect();
    let so_far = |name: &str| -> Option<f64> {
        let [(fd, fm), (md, mm)] = estimate?;
        let i = names.iter().position(|n| *n == name)?;
        Some([md, mm, fd, fm][i])
    };
    let _ = moment_row;
    egui::Grid::new("tank derivatives").striped(true).show(ui, |ui| {
        for h in ["derivative", "so far", "whole test", "model", "error"] {
            ui.strong(h);
        }
        ui.end_row();
        for (name, d) in &report.derivatives {
            ui.label(*name);
            ui.label(so_far(name).map_or("—".into(), |v| significant(v, 5)));
            ui.label(significant(d.value, 5));
            ui.label(significant(d.model, 5));
            ui.label(format!("{} %", fixed(d.error_pct, 3)));
            ui.end_row();
        }
    });
}

/// The motion's velocity amplitude V and ω of a PMM report: aω (sway, heave) or ψ₀ω = aω²/U (yaw, pitch).
fn velocity_amplitude(test: TankTest, report: &TankReport) -> (f64, f64) {
    let omega = std::f64::consts::TAU * report.frequency_hz.unwrap_or(0.0);
    let a = report.amplitude_m.unwrap_or(0.0);
    let yaw_like = matches!(test, TankTest::PureYaw | TankTest::PurePitch);
    (
        if yaw_like {
            a * omega * omega / report.speed_m_s
        } else {
            a * omega
        },
        omega,
    )
}

/// The hull on the carriage's track at phase ωt: displaced by a·sin ωt (drawn exaggerated), turned with the path for
/// yaw and pitch; plan view (sway, yaw) or side view (heave, pitch).
fn carriage(ui: &mut egui::Ui, test: TankTest, phase: f64) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(WIDTH - 20.0, DRAWING_HEIGHT), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    let centre = rect.center();
    let track = egui::Stroke::new(1.0, egui::Color32::GRAY);
    painter.line_segment([rect.left_center(), rect.right_center()], track);
    let offset = DRAWN_AMPLITUDE * phase.sin() as f32;
    let yaw_like = matches!(test, TankTest::PureYaw | TankTest::PurePitch);
    // The drawn heading: the path's tangent, exaggerated as the offset is.
    let angle = if yaw_like { 0.35 * phase.cos() as f32 } else { 0.0 };
    let half = egui::vec2(0.32 * rect.width(), 0.0);
    let (c, s) = (angle.cos(), angle.sin());
    let along = egui::vec2(half.x * c, half.x * s);
    let hull_centre = centre + egui::vec2(0.0, offset);
    let beam = 7.0;
    let normal = egui::vec2(-s, c) * beam;
    let nose = hull_centre + along;
    let tail = hull_centre - along;
    let outline = vec![
        nose,
        hull_centre + along * 0.7 + normal,
        tail + along * 0.1 + normal * 0.6,
        tail,
        tail + along * 0.1 - normal * 0.6,
        hull_centre + along * 0.7 - normal,
    ];
    painter.add(egui::Shape::convex_polygon(
        outline,
        MAIN_COLOR.gamma_multiply(0.5),
        egui::Stroke::new(1.5, MAIN_COLOR),
    ));
    // The strut to the carriage.
    painter.line_segment(
        [centre + egui::vec2(0.0, -DRAWING_HEIGHT / 2.0), hull_centre],
        egui::Stroke::new(2.0, egui::Color32::DARK_GRAY),
    );
    painter.text(
        rect.left_top(),
        egui::Align2::LEFT_TOP,
        if test.is_vertical() {
            "side view, bow right"
        } else {
            "plan view, bow right"
        },
        egui::FontId::proportional(10.0),
        egui::Color32::GRAY,
    );
}

/// The identification of the session's own run: a button, then Nomoto's K and T and the linear model's eigenvalues
/// beside the linearisation's.
fn identification_view(ui: &mut egui::Ui, view: &LabView, actions: &mut Actions) {
    ui.horizontal(|ui| {
        if ui
            .button("Identify this run")
            .on_hover_text("fit Nomoto 1 and the linear sway–yaw model to the run up to the playhead (dorsal identify)")
            .clicked()
        {
            actions.identify_run = true;
        }
        if let Some(id) = view.identification {
            ui.label(egui::RichText::new(format!("the run to t = {} s", fixed(id.until_s, 1))).small());
        }
    });
    let Some(id) = view.identification else {
        return;
    };
    let fraction = view.session.main.sample_at(view.session.time_s).fin_fraction;
    let linearised = view.session.stability.current(fraction).as_ref().ok();
    egui::Grid::new("identified").striped(true).show(ui, |ui| {
        for h in ["", "identified", "linear model"] {
            ui.strong(h);
        }
        ui.end_row();
        let k =
            |r: &Result<dorsal_core::ident::Identification, _>| r.as_ref().ok().and_then(|i| i.derived.nomoto_k_per_s);
        let t = |r: &Result<dorsal_core::ident::Identification, _>| r.as_ref().ok().and_then(|i| i.derived.nomoto_t_s);
        let rows: [(&str, Option<f64>, Option<f64>); 4] = [
            (
                "Nomoto K (1/s)",
                k(&id.nomoto),
                linearised.map(|s| s.horizontal.nomoto_k_per_s),
            ),
            (
                "Nomoto T (s)",
                t(&id.nomoto),
                linearised.map(|s| s.horizontal.nomoto_t_s()),
            ),
            (
                "slow λ (1/s)",
                id.linear.as_ref().ok().map(|i| i.derived.eigenvalues[0][0]),
                linearised.map(|s| s.horizontal.eigenvalues[0].re),
            ),
            (
                "fast λ (1/s)",
                id.linear.as_ref().ok().map(|i| i.derived.eigenvalues[1][0]),
                linearised.map(|s| s.horizontal.eigenvalues[1].re),
            ),
        ];
        for (name, identified, model) in rows {
            ui.label(name);
            ui.label(identified.map_or("—".into(), |v| significant(v, 4)));
            ui.label(model.map_or("—".into(), |v| significant(v, 4)));
            ui.end_row();
        }
    });
    for e in [&id.nomoto, &id.linear].into_iter().filter_map(|r| r.as_ref().err()) {
        ui.label(egui::RichText::new(e.to_string()).small().weak());
    }
    ui.label(
        egui::RichText::new(
            "a large maneuver identifies the nonlinear vehicle: its K and T fall below the linearisation's \
             (docs/identification.md)",
        )
        .small()
        .weak(),
    );
}
