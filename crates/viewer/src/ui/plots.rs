//! The bottom panel: live plots of the vehicle and the ghost (overlaid; one legend above them, none over the
//! curves) up to the playhead, and the timeline that scrubs back through the session, pauses and single-steps.

use egui_plot::{Line, Plot, VLine};

use super::settings::ViewerSettings;
use super::view::{Actions, LabView, GHOST_COLOR, MAIN_COLOR};
use dorsal_core::engine::RunSample;
use dorsal_lab::lab::session::LabRun;

/// A plotted quantity: a value of each run sample, with its setpoint as a second (dashed) line if it has one.
#[derive(Clone, Copy)]
struct Series {
    name: &'static str,
    value: fn(&RunSample) -> f64,
    setpoint: Option<fn(&RunSample) -> Option<f64>>,
    /// The least span of its axis (its unit): a flat line reads as flat, not as integrator noise magnified.
    min_span: f64,
}

const fn series(name: &'static str, value: fn(&RunSample) -> f64, min_span: f64) -> Series {
    Series {
        name,
        value,
        setpoint: None,
        min_span,
    }
}

/// The heading (deg) and its setpoint drawn within ±180° of it (a setpoint is an angle, the heading runs on).
const HEADING: Series = Series {
    name: "heading (deg)",
    value: |s| s.state.attitude_rad.z.to_degrees(),
    setpoint: Some(|s| {
        let heading = s.state.attitude_rad.z.to_degrees();
        s.setpoints
            .heading_rad
            .map(|h| heading + (h.to_degrees() - heading + 180.0).rem_euclid(360.0) - 180.0)
    }),
    min_span: 1.0,
};

const SERIES: [Series; 4] = [
    series("yaw rate (deg/s)", |s| s.state.rate_rad_s.z.to_degrees(), 0.1),
    series("rudder (deg)", |s| s.actual.rudder_rad.to_degrees(), 1.0),
    HEADING,
    series("speed (m/s)", |s| s.state.speed_m_s(), 0.01),
];

const SERIES_6DOF: Series = Series {
    name: "depth (m)",
    value: |s| s.state.position_m.z,
    setpoint: Some(|s| s.setpoints.depth_m),
    min_span: 0.1,
};

/// On a mission the first plot is the cross-track error (m, positive to starboard of the path).
const CROSS_TRACK: &str = "cross-track (m)";

/// Colour of the setpoints' lines.
const SETPOINT_COLOR: egui::Color32 = egui::Color32::from_rgb(250, 240, 160);

/// Height of the plots panel (points).
pub const PANEL_HEIGHT: f32 = 230.0;

/// Most points drawn per line (older samples are thinned): egui's tessellation stays bounded.
pub const MAX_PLOT_POINTS: usize = 600;

/// `value` of the run's samples up to `t_s` (thinned to [`MAX_PLOT_POINTS`]) and at `t_s`; samples where it is
/// `None` are left out.
fn points(run: &LabRun, t_s: f64, value: impl Fn(usize, &RunSample) -> Option<f64>) -> Vec<[f64; 2]> {
    let samples = run.samples_until(t_s);
    let stride = samples.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let mut out: Vec<[f64; 2]> = samples
        .iter()
        .enumerate()
        .step_by(stride)
        .filter_map(|(i, s)| Some([s.time_s, value(i, s)?]))
        .collect();
    let now = run.sample_at(t_s);
    if let Some(v) = value(samples.len(), &now) {
        out.push([now.time_s, v]);
    }
    out
}

/// The lines of `series` for one run: the value, and the setpoint where there is one.
fn lines(run: &LabRun, t_s: f64, series: Series) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    if series.name == CROSS_TRACK {
        // The leg of each sample by the engine's rule; the playhead's point (index past the samples) from its own.
        let track = run.run().track().unwrap_or_default();
        let now = run.track_at(t_s).map(|p| p.errors.cross_m);
        let until = run.samples_until(t_s).len();
        let cross = |i: usize, _: &RunSample| {
            if i < until {
                track.get(i).map(|p| p.errors.cross_m)
            } else {
                now
            }
        };
        return (points(run, t_s, cross), Vec::new());
    }
    let setpoint = series.setpoint.map_or_else(Vec::new, |f| points(run, t_s, |_, s| f(s)));
    (points(run, t_s, |_, s| Some((series.value)(s))), setpoint)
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
            if session.maneuver.dof == dorsal_core::model::motion::Dof::Six {
                series[3] = SERIES_6DOF;
            }
            if session.maneuver.mission().is_some() {
                series[0] = self::series(CROSS_TRACK, |_| 0.0, 0.1);
            }
            let width = (ui.available_width() / series.len() as f32 - 8.0).max(60.0);
            let height = (ui.available_height() - 24.0).max(60.0);
            ui.horizontal(|ui| {
                for series in series {
                    ui.vertical(|ui| {
                        ui.label(series.name);
                        let (value, setpoint) = lines(&session.main, session.time_s, series);
                        let ghost = session.ghost.as_ref().map(|g| lines(g, session.time_s, series).0);
                        let (lo, hi) = value
                            .iter()
                            .chain(&setpoint)
                            .chain(ghost.iter().flatten())
                            .map(|p| p[1])
                            .filter(|v| v.is_finite())
                            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
                        let (lo, hi) = if lo <= hi {
                            dorsal_core::format::axis_range(lo, hi, series.min_span)
                        } else {
                            (-0.5 * series.min_span, 0.5 * series.min_span)
                        };
                        Plot::new(series.name)
                            .width(width)
                            .height(height)
                            .allow_scroll(false)
                            .include_y(lo)
                            .include_y(hi)
                            .show(ui, |plot| {
                                if !setpoint.is_empty() {
                                    plot.line(
                                        Line::new("setpoint", setpoint)
                                            .color(SETPOINT_COLOR)
                                            .style(egui_plot::LineStyle::dashed_loose()),
                                    );
                                }
                                plot.line(Line::new("vehicle", value).color(MAIN_COLOR));
                                if let Some(ghost) = ghost {
                                    plot.line(Line::new("ghost", ghost).color(GHOST_COLOR));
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
        entry(ui, "- -", SETPOINT_COLOR, "setpoint");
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
            format!(
                "ends at {} s ({})",
                dorsal_core::format::fixed(end, 2),
                session.main.run().ended_by.key()
            )
        };
        let line = format!("{state} · {plan}");
        // Room after the slider for its value box and the whole state line ("running · ends at 280.45 s
        // (last_waypoint)" was cut).
        let font = egui::TextStyle::Body.resolve(ui.style());
        let line_width = ui
            .painter()
            .layout_no_wrap(line.clone(), font, egui::Color32::WHITE)
            .size()
            .x;
        ui.spacing_mut().slider_width = (ui.available_width() - line_width - 130.0).max(100.0);
        // Two decimals shown, the playhead held as it is, so that a change is the user's: a slider with fixed
        // decimals stores its rounding every frame and reports it as a change, and no tolerance tells that from a
        // move (0.445 s rounds to 0.45, 0.0050000000000000044 away in binary; the browser's 0.1 ms clock puts the
        // playhead on such a midpoint every hundred frames or so, and the lab paused there).
        let r = ui.add(
            egui::Slider::new(&mut t, 0.0..=end)
                .text("t (s)")
                .custom_formatter(|v, _| dorsal_core::format::fixed(v, 2)),
        );
        if r.changed() {
            settings.paused = true;
            actions.seek_s = Some(t);
        }
        ui.label(line);
    });
}
