//! The report's figures as PNG files (plotters): line charts and heat maps, both models side by side.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor;

use super::studies::Studies;
use super::{ReportError, Result};
use crate::analysis::balance::grouped;
use crate::maneuvers::turn_metrics::TurnMetrics;

/// Figure size of a 2 × 2 panel figure (px).
const SIZE: (u32, u32) = (1400, 1000);

/// A colour-blind-safe palette (Okabe–Ito, then greys).
const PALETTE: [RGBColor; 10] = [
    RGBColor(0, 0, 0),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(213, 94, 0),
    RGBColor(0, 114, 178),
    RGBColor(204, 121, 167),
    RGBColor(240, 228, 66),
    RGBColor(120, 120, 120),
    RGBColor(180, 180, 180),
];

/// One line of a chart.
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points (x, y); non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
}

/// One panel of a figure.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.06).max(1e-6 * (1.0 + hi.abs()));
    (lo - pad, hi + pad)
}

/// A horizontal bar chart ("tornado") in one panel: one bar per label, in the given order from the top, negative
/// to the left; the labels stand in the left part of the panel.
pub fn bar_panel(area: &Area, title: &str, x_label: &str, bars: &[(String, f64)]) -> Result<()> {
    let extent = bars.iter().fold(1e-9f64, |m, (_, v)| m.max(v.abs())) * 1.1;
    let n = bars.len() as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(10)
        .build_cartesian_2d(-2.6 * extent..extent, 0.0..n)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .disable_y_mesh()
        .y_labels(0)
        .label_style(("sans-serif", 13))
        .draw()?;
    chart.draw_series(bars.iter().enumerate().map(|(i, (_, v))| {
        let top = n - i as f64 - 0.1;
        let color = if *v >= 0.0 { PALETTE[5] } else { PALETTE[4] };
        Rectangle::new([(0.0, top - 0.8), (*v, top)], color.filled())
    }))?;
    chart.draw_series(bars.iter().enumerate().map(|(i, (label, v))| {
        let y = n - i as f64 - 0.5;
        Text::new(
            format!("{label} ({v:+.2})"),
            (-2.55 * extent, y),
            ("sans-serif", 13).into_font(),
        )
    }))?;
    chart.draw_series(std::iter::once(PathElement::new(vec![(0.0, 0.0), (0.0, n)], BLACK)))?;
    Ok(())
}

/// A line chart in one panel.
pub fn line_panel(
    area: &Area,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    equal_axes: bool,
) -> Result<()> {
    let (mut x0, mut x1) = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (mut y0, mut y1) = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    if equal_axes {
        let (w, h) = area.dim_in_pixel();
        let scale = ((x1 - x0) / w as f64).max((y1 - y0) / h as f64);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        (x0, x1) = (cx - 0.5 * scale * w as f64, cx + 0.5 * scale * w as f64);
        (y0, y1) = (cy - 0.5 * scale * h as f64, cy + 0.5 * scale * h as f64);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .draw()?;
    for (i, s) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let points: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?
            .label(s.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        if points.len() <= 25 {
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
        }
    }
    if series.len() > 1 {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

/// A heat map over (x, y) cells with a value label in each cell.
pub fn heatmap_panel(
    area: &Area,
    title: &str,
    x_label: &str,
    y_label: &str,
    xs: &[f64],
    ys: &[f64],
    value: &dyn Fn(f64, f64) -> f64,
) -> Result<()> {
    // Cells as wide as the smallest spacing of the grid.
    let step = |v: &[f64]| v.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min).min(1e9);
    let (dx, dy) = (
        step(xs).min(if xs.len() > 1 { f64::INFINITY } else { 1.0 }),
        step(ys).min(if ys.len() > 1 { f64::INFINITY } else { 1.0 }),
    );
    let x_range = (xs[0] - 0.5 * dx)..(xs[xs.len() - 1] + 0.5 * dx);
    let y_range = (ys[0] - 0.5 * dy)..(ys[ys.len() - 1] + 0.5 * dy);
    let values: Vec<f64> = xs.iter().flat_map(|&x| ys.iter().map(move |&y| value(x, y))).collect();
    let (lo, hi) = bounds(values.iter().copied());
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range, y_range)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .draw()?;
    for &x in xs {
        for &y in ys {
            let v = value(x, y);
            let t = if v.is_finite() {
                ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let color = ViridisRGB::get_color(t);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x - 0.5 * dx, y - 0.5 * dy), (x + 0.5 * dx, y + 0.5 * dy)],
                color.filled(),
            )))?;
        }
    }
    if xs.len() * ys.len() <= 120 {
        for &x in xs {
            for &y in ys {
                let text = format!("{:.1}", value(x, y));
                let style = TextStyle::from(("sans-serif", 11))
                    .color(&WHITE)
                    .pos(text_anchor::Pos::new(
                        text_anchor::HPos::Center,
                        text_anchor::VPos::Center,
                    ));
                chart.draw_series(std::iter::once(Text::new(text, (x, y), style)))?;
            }
        }
    }
    Ok(())
}

/// Renders a figure of `rows × cols` panels into `path` (in the report's staging directory, which makes the whole
/// report atomic).
pub fn figure(path: &Path, rows: usize, cols: usize, draw: &dyn Fn(&[Area]) -> Result<()>) -> Result<()> {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((rows, cols));
    draw(&panels)?;
    // The encoder's error is a debug dump of its I/O error: say what failed and why, plainly.
    root.present()
        .map_err(|e| ReportError::Write(format!("cannot write {name}: {}", plain_reason(&e.to_string()))))
}

/// The I/O reason inside the PNG encoder's debug-formatted error (`… error: "No space left on device (os error
/// 28)" …`), or its first line.
fn plain_reason(dump: &str) -> String {
    let quoted = dump
        .split_once("error: \"")
        .and_then(|(_, rest)| rest.split_once('"'))
        .map(|(reason, _)| reason.to_string());
    quoted.unwrap_or_else(|| dump.lines().next().unwrap_or_default().to_string())
}

fn metric_series(
    name: String,
    rows: impl Iterator<Item = (f64, TurnMetrics)>,
    metric: &dyn Fn(&TurnMetrics) -> f64,
) -> Series {
    Series {
        name,
        points: rows.map(|(r, m)| (r, metric(&m))).collect(),
    }
}

/// A metric of a turn with its axis label.
pub type LabelledMetric = (&'static str, fn(&TurnMetrics) -> f64);

/// A named value over the (rudder, fin angle) plane.
type MapValue<'a> = (&'static str, Box<dyn Fn(f64, f64) -> f64 + 'a>);

/// The four steady-turn metrics of the thesis, with their axis labels.
pub const STEADY_METRICS: [LabelledMetric; 4] = [
    ("turning radius (m)", |m| m.radius_m.unwrap_or(f64::NAN)),
    ("yaw rate (deg/s)", |m| m.yaw_rate_deg_s),
    ("drift angle (deg)", |m| m.drift_deg),
    ("final surge (m/s)", |m| m.surge_m_s),
];

/// The four transient metrics (Fig. 38), with their axis labels.
pub const TRANSIENT_METRICS: [LabelledMetric; 4] = [
    ("rise time to 90 % (s)", |m| m.rise_time_s.unwrap_or(f64::NAN)),
    ("yaw-rate overshoot (%)", |m| m.overshoot_pct),
    ("settling time to 2 % (s)", |m| m.settle_time_s.unwrap_or(f64::NAN)),
    ("time to 90° heading (s)", |m| m.time_to_90_deg_s.unwrap_or(f64::NAN)),
];

/// Figs. 11–14: the turning circles for every rudder angle, both models.
pub fn circles(path: &Path, studies: &[&Studies]) -> Result<()> {
    figure(path, 1, studies.len(), &|panels| {
        for (panel, s) in panels.iter().zip(studies) {
            let series: Vec<Series> = s
                .bare_turns
                .iter()
                .map(|t| Series {
                    name: format!("δr = {}°", t.spec.rudder_deg),
                    points: t
                        .samples()
                        .iter()
                        .map(|p| (p.state.position_m.y, p.state.position_m.x))
                        .collect(),
                })
                .collect();
            line_panel(
                panel,
                &format!("{} — 65 s", s.preset),
                "east y (m)",
                "north x (m)",
                &series,
                true,
            )?;
        }
        Ok(())
    })
}

/// Fig. 15: the steady metrics against rudder angle, both models in each panel.
pub fn rudder_summary(path: &Path, studies: &[&Studies]) -> Result<()> {
    figure(path, 2, 2, &|panels| {
        for (panel, (label, metric)) in panels.iter().zip(STEADY_METRICS) {
            let series: Vec<Series> = studies
                .iter()
                .map(|s| {
                    metric_series(
                        s.preset.clone(),
                        s.bare.iter().map(|r| (r.point.rudder_deg, r.metrics)),
                        &metric,
                    )
                })
                .collect();
            line_panel(panel, label, "rudder angle (deg)", label, &series, false)?;
        }
        Ok(())
    })
}

/// Figs. 17–21: the steady force balance (Y and N by group) against rudder angle, one column per model.
pub fn force_balance(path: &Path, studies: &[&Studies]) -> Result<()> {
    figure(path, 2, studies.len(), &|panels| {
        for (row, (axis, unit)) in [(1usize, "Y (N)"), (5usize, "N (N·m)")].iter().enumerate() {
            for (col, s) in studies.iter().enumerate() {
                let groups: Vec<&str> = grouped(&s.bare[0].steady_forces).iter().map(|g| g.0).collect();
                let series: Vec<Series> = groups
                    .iter()
                    .enumerate()
                    .filter(|(_, g)| !matches!(**g, "dorsal_fin" | "hydrostatics" | "propulsion" | "stern_planes"))
                    .map(|(i, g)| Series {
                        name: g.to_string(),
                        points: s
                            .bare
                            .iter()
                            .map(|r| (r.point.rudder_deg, grouped(&r.steady_forces)[i].1[*axis]))
                            .collect(),
                    })
                    .collect();
                line_panel(
                    &panels[row * studies.len() + col],
                    &format!("{} — steady {unit}", s.preset),
                    "rudder angle (deg)",
                    unit,
                    &series,
                    false,
                )?;
            }
        }
        Ok(())
    })
}

/// A 2 × 2 figure of metrics against rudder angle, one line for the bare vehicle and one per fin x (angle 0).
pub fn fin_location(path: &Path, s: &Studies, metrics: &[LabelledMetric; 4]) -> Result<()> {
    figure(path, 2, 2, &|panels| {
        for (panel, (label, metric)) in panels.iter().zip(metrics) {
            let mut series = vec![metric_series(
                "bare".into(),
                s.bare.iter().map(|r| (r.point.rudder_deg, r.metrics)),
                metric,
            )];
            for &x in &s.grid.fin_xs_m {
                let rows = s
                    .grid
                    .rudders_deg
                    .iter()
                    .filter_map(|&r| s.finned_at(r, 0.0, x).map(|row| (r, row.metrics)));
                series.push(metric_series(format!("fin x = {x} m"), rows, metric));
            }
            line_panel(
                panel,
                &format!("{} — {label}", s.preset),
                "rudder angle (deg)",
                label,
                &series,
                false,
            )?;
        }
        Ok(())
    })
}

/// Figs. 30–37: heat maps over rudder × fin angle at the table's x.
pub fn fin_angle_maps(path: &Path, s: &Studies) -> Result<()> {
    let x = s.grid.table_x_m;
    let at = |r: f64, a: f64| s.finned_at(r, a, x).map(|row| row.metrics);
    figure(path, 2, 2, &|panels| {
        let maps: [MapValue; 4] = [
            (
                "yaw-rate gain over bare (%)",
                Box::new(|r, a| {
                    at(r, a).map_or(f64::NAN, |m| {
                        100.0 * (m.yaw_rate_deg_s / s.bare_at(r).metrics.yaw_rate_deg_s - 1.0)
                    })
                }),
            ),
            (
                "turning radius (m)",
                Box::new(|r, a| at(r, a).and_then(|m| m.radius_m).unwrap_or(f64::NAN)),
            ),
            (
                "drift angle (deg)",
                Box::new(|r, a| at(r, a).map_or(f64::NAN, |m| m.drift_deg)),
            ),
            (
                "final speed (m/s)",
                Box::new(|r, a| at(r, a).map_or(f64::NAN, |m| m.speed_m_s)),
            ),
        ];
        for (panel, (label, value)) in panels.iter().zip(maps.iter()) {
            heatmap_panel(
                panel,
                &format!("{}: {label}, fin x = {x} m", s.preset),
                "rudder angle (deg)",
                "fin angle (deg)",
                &s.grid.rudders_deg,
                &s.grid.fin_angles_deg,
                value.as_ref(),
            )?;
        }
        Ok(())
    })
}

/// Figs. 43–44: yaw-rate histories at rudder 10°, bare and counter-rotated fin, both models.
pub fn yaw_rate_histories(path: &Path, studies: &[&Studies]) -> Result<()> {
    figure(path, 1, studies.len(), &|panels| {
        for (panel, s) in panels.iter().zip(studies) {
            let series: Vec<Series> = s
                .yaw_rate_histories
                .iter()
                .map(|(n, p)| Series {
                    name: n.clone(),
                    points: p.clone(),
                })
                .collect();
            line_panel(
                panel,
                &format!(
                    "{} — rudder step to {}°",
                    s.preset,
                    s.grid.rudders_deg.last().unwrap_or(&10.0)
                ),
                "time (s)",
                "yaw rate (deg/s)",
                &series,
                false,
            )?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_encoders_debug_dump_becomes_its_plain_reason() {
        let dump = r#"backend error: Drawing backend error: ImageError(IoError(Custom { kind: Other, error: "No space left on device (os error 28)" }))"#;
        assert_eq!(super::plain_reason(dump), "No space left on device (os error 28)");
        assert_eq!(super::plain_reason("plain words\nmore"), "plain words");
    }
}
