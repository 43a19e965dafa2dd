//! The report's figures as PNG files (plotters): line charts and heat maps, both models side by side.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor;

use super::error::{ReportError, Result};
use super::studies::Studies;
use super::style;
use dorsal_core::maneuvers::turn_metrics::TurnMetrics;
use dorsal_core::model::forces::groups::grouped;

/// One line of a chart.
pub struct Series {
    /// Legend label; it also says the series' configuration and so its colour ([`style::configuration`]).
    pub name: String,
    /// Points (x, y); non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
}

/// One panel of a figure.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Where a panel put its title and its legend (px, in the figure), and how many of its lines pass under the
/// legend: what [`figure`] checks before it writes the file.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelLayout {
    /// The panel's title.
    pub title: String,
    /// The panel's rectangle.
    pub panel_px: style::PixelRect,
    /// The title's rectangle.
    pub title_px: style::PixelRect,
    /// The legend's rectangle, if the panel has one.
    pub legend_px: Option<style::PixelRect>,
    /// The number of lines that pass within 4 px of the legend (0 when the legend covers no data).
    pub lines_under_legend: usize,
}

impl PanelLayout {
    /// The layout of a panel of `area` with its title at `title_px` and no legend.
    fn without_legend(title: &str, area: &Area, title_px: style::PixelRect) -> Self {
        Self {
            title: title.to_string(),
            panel_px: panel_rect(area),
            title_px,
            legend_px: None,
            lines_under_legend: 0,
        }
    }

    /// What is wrong with the layout, if anything: a title wider than its panel, a legend over a line.
    fn problem(&self) -> Option<String> {
        let [px, _, pw, _] = self.panel_px;
        let [tx, _, tw, _] = self.title_px;
        if tx < px || tx + tw > px + pw {
            return Some(format!("the title {:?} is wider than its panel", self.title));
        }
        (self.lines_under_legend > 0).then(|| {
            format!(
                "the legend of {:?} covers {} of its lines",
                self.title, self.lines_under_legend
            )
        })
    }
}

/// The data's range with 6 % to spare on each side (0..1 without data).
fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let (lo, hi) = dorsal_core::format::axis_range(lo, hi, 1e-6 * (1.0 + hi.abs().max(lo.abs())));
    let pad = (hi - lo) * 0.06;
    (lo - pad, hi + pad)
}

/// The title drawn at the top of `area` at the largest size up to [`style::TITLE_PX`] at which it fits; the area
/// below it and the title's rectangle (px, in the figure).
fn titled<'a>(area: &Area<'a>, title: &str) -> Result<(Area<'a>, style::PixelRect)> {
    let (w, _) = area.dim_in_pixel();
    let room = w as i32 - 20;
    let mut size = style::TITLE_PX;
    let mut text = area.estimate_text_size(title, &TextStyle::from((style::FONT, size)))?;
    while text.0 as i32 > room && size > style::MIN_TITLE_PX {
        size -= 1;
        text = area.estimate_text_size(title, &TextStyle::from((style::FONT, size)))?;
    }
    let (x0, y0) = area.get_base_pixel();
    let left = (w as i32 - text.0 as i32) / 2;
    area.draw(&Text::new(
        title.to_string(),
        (left, 6),
        (style::FONT, size).into_font().color(&BLACK),
    ))?;
    let below = area.split_vertically(text.1 as i32 + 14).1;
    Ok((below, [x0 + left, y0 + 6, text.0 as i32, text.1 as i32]))
}

/// The width of a vertical axis's label area (px) for the range `(lo, hi)`: its widest tick label and the axis
/// description beside it.
fn tick_area_px(area: &Area, (lo, hi): (f64, f64)) -> Result<u32> {
    let style = TextStyle::from((style::FONT, style::LABEL_PX));
    let mut widest = 0;
    for v in [lo, hi, 0.5 * (lo + hi)] {
        widest = widest.max(area.estimate_text_size(&tick(v, hi - lo), &style)?.0);
    }
    Ok(widest + style::LABEL_PX + 22)
}

/// A tick label: the tick step's decimals, no negative zero.
fn tick(v: f64, span: f64) -> String {
    dorsal_core::format::fixed(v, style::tick_decimals(span, 8))
}

/// A horizontal bar chart ("tornado") in one panel: one bar per label, in the given order from the top, negative
/// to the left; the labels (with the values) on the vertical axis, the horizontal axis fitted to the bars.
pub fn bar_panel(area: &Area, title: &str, x_label: &str, bars: &[(String, f64)]) -> Result<PanelLayout> {
    let (body, title_px) = titled(area, title)?;
    let (lo, hi) = bounds(bars.iter().map(|(_, v)| *v).chain([0.0]));
    let n = bars.len();
    let label_of = |i: usize| {
        bars.get(i).map_or(String::new(), |(l, v)| {
            format!("{l} ({})", dorsal_core::format::signed(*v, 2))
        })
    };
    let font = TextStyle::from((style::FONT, 13));
    let label_px = (0..n)
        .map(|i| body.estimate_text_size(&label_of(i), &font).map(|s| s.0))
        .collect::<std::result::Result<Vec<_>, _>>()?
        .into_iter()
        .max()
        .unwrap_or(0);
    let mut chart = ChartBuilder::on(&body)
        .margin(10)
        .x_label_area_size(44)
        .y_label_area_size(label_px + 16)
        .build_cartesian_2d(lo..hi, (0..n.saturating_sub(1)).into_segmented())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .disable_y_mesh()
        .y_labels(n)
        .x_labels(8)
        .x_label_formatter(&|v| tick(*v, hi - lo))
        .y_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => n.checked_sub(1 + *i).map_or(String::new(), label_of),
            _ => String::new(),
        })
        .label_style((style::FONT, 13))
        .axis_desc_style((style::FONT, style::LABEL_PX))
        .draw()?;
    chart.draw_series(bars.iter().enumerate().map(|(i, (_, v))| {
        let row = n - 1 - i;
        let color = if *v >= 0.0 {
            style::PALETTE[4]
        } else {
            style::PALETTE[3]
        };
        let mut bar = Rectangle::new(
            [(0.0, SegmentValue::Exact(row)), (*v, SegmentValue::Exact(row + 1))],
            color.filled(),
        );
        bar.set_margin(4, 4, 0, 0);
        bar
    }))?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, SegmentValue::Exact(0)), (0.0, SegmentValue::Exact(n))],
        BLACK,
    )))?;
    Ok(PanelLayout::without_legend(title, area, title_px))
}

/// The rectangle of `area` (px, in the figure).
fn panel_rect(area: &Area) -> style::PixelRect {
    let (x, y) = area.get_base_pixel();
    let (w, h) = area.dim_in_pixel();
    [x, y, w as i32, h as i32]
}

/// A line chart's axes over `x` × `y` (m, s, deg: any unit) in a panel.
type LineChart<'a> = ChartContext<
    'a,
    BitMapBackend<'a>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The axes of a line chart over `xr` × `yr` in `body`, its vertical axis's label area fitted to its tick labels.
fn line_chart<'a>(body: &Area<'a>, xr: (f64, f64), yr: (f64, f64)) -> Result<LineChart<'a>> {
    Ok(ChartBuilder::on(body)
        .margin(10)
        .x_label_area_size(44)
        .y_label_area_size(tick_area_px(body, yr)?)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?)
}

/// A line chart in one panel, its legend (with more than one series) in the first corner no line crosses, or, when
/// every one is crossed, above the data in room the vertical axis makes for it.
pub fn line_panel(
    area: &Area,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    equal_axes: bool,
) -> Result<PanelLayout> {
    let (body, title_px) = titled(area, title)?;
    let finite = finite_points(series);
    let (x0, x1) = bounds(finite.iter().flatten().map(|p| p.0));
    let (y0, y1) = bounds(finite.iter().flatten().map(|p| p.1));
    let names: Vec<&str> = series.iter().map(|s| s.name.as_str()).collect();
    let looks = style::looks(&names);
    let legend_size = legend_size_px(&body, &names)?;
    // The chart, drawn once or, when the legend finds no free corner, again with room above the data.
    let mut top = y1;
    for attempt in 0..2 {
        if attempt > 0 {
            body.fill(&WHITE)?;
        }
        let (mut xr, mut yr) = ((x0, x1), (y0, top));
        let mut chart = line_chart(&body, xr, yr)?;
        if equal_axes {
            let (w, h) = chart.plotting_area().dim_in_pixel();
            let scale = ((xr.1 - xr.0) / w as f64).max((yr.1 - yr.0) / h as f64);
            let (cx, cy) = (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1));
            xr = (cx - 0.5 * scale * w as f64, cx + 0.5 * scale * w as f64);
            yr = (cy - 0.5 * scale * h as f64, cy + 0.5 * scale * h as f64);
            body.fill(&WHITE)?;
            chart = line_chart(&body, xr, yr)?;
        }
        draw_axes(&mut chart, (x_label, y_label), xr, yr)?;
        let plot = chart.plotting_area().clone();
        let (base_x, base_y) = plot.get_base_pixel();
        let (pw, ph) = plot.dim_in_pixel();
        let lines: Vec<Vec<(i32, i32)>> = finite
            .iter()
            .map(|pts| {
                pts.iter()
                    .map(|p| {
                        let (x, y) = plot.map_coordinate(p);
                        (x - base_x, y - base_y)
                    })
                    .collect()
            })
            .collect();
        let place = legend_size.map(|size| style::legend_place((pw as i32, ph as i32), size, &lines));
        if attempt == 0 {
            if let (Some(None), Some(size)) = (place, legend_size) {
                top = style::headroom(y0, y1, size.1 + 2 * style::LEGEND_INSET_PX + 4, ph as i32);
                continue;
            }
        }
        draw_lines(&mut chart, &finite, &looks)?;
        let mut layout = PanelLayout::without_legend(title, area, title_px);
        if let (Some(size), Some(place)) = (legend_size, place) {
            // The place found, or (crossed everywhere even with the room made) the upper right, counted.
            let rect = place.unwrap_or([
                pw as i32 - size.0 - style::LEGEND_INSET_PX,
                style::LEGEND_INSET_PX,
                size.0,
                size.1,
            ]);
            draw_legend(&plot.strip_coord_spec(), rect, &names, &looks)?;
            layout.legend_px = Some([rect[0] + base_x, rect[1] + base_y, rect[2], rect[3]]);
            layout.lines_under_legend = style::lines_within(&lines, rect, 4);
        }
        return Ok(layout);
    }
    unreachable!("the second attempt returns")
}

/// Each series' finite points.
fn finite_points(series: &[Series]) -> Vec<Vec<(f64, f64)>> {
    series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect()
        })
        .collect()
}

/// The legend's size (px) for series named `names`: none for one series.
fn legend_size_px(body: &Area, names: &[&str]) -> Result<Option<(i32, i32)>> {
    if names.len() < 2 {
        return Ok(None);
    }
    let legend_font = TextStyle::from((style::FONT, style::LEGEND_PX));
    let widest = names
        .iter()
        .map(|n| body.estimate_text_size(n, &legend_font).map(|s| s.0 as i32))
        .collect::<std::result::Result<Vec<_>, _>>()?
        .into_iter()
        .max()
        .unwrap_or(0);
    Ok(Some((widest + 46, style::LEGEND_ROW_PX * names.len() as i32 + 10)))
}

/// The axes' mesh, ticks and labels (`labels`: x, y) over `xr` × `yr`.
fn draw_axes(chart: &mut LineChart, labels: (&str, &str), xr: (f64, f64), yr: (f64, f64)) -> Result<()> {
    chart
        .configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| tick(*v, xr.1 - xr.0))
        .y_label_formatter(&|v| tick(*v, yr.1 - yr.0))
        .label_style((style::FONT, style::LABEL_PX))
        .axis_desc_style((style::FONT, style::LABEL_PX))
        .draw()?;
    Ok(())
}

/// Each series' line in its look (dashed or solid), with markers where it has few points.
fn draw_lines(chart: &mut LineChart, finite: &[Vec<(f64, f64)>], looks: &[(RGBColor, bool)]) -> Result<()> {
    for (pts, &(color, dashed)) in finite.iter().zip(looks) {
        let stroke = color.stroke_width(style::LINE_PX);
        if dashed {
            chart.draw_series(DashedLineSeries::new(pts.clone(), 8, 5, stroke))?;
        } else {
            chart.draw_series(LineSeries::new(pts.clone(), stroke))?;
        }
        if pts.len() <= 25 {
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
        }
    }
    Ok(())
}

/// A legend in `rect` (px, in `area`): a white box, and per series a sample of its line and its name.
fn draw_legend(area: &Area, rect: style::PixelRect, names: &[&str], looks: &[(RGBColor, bool)]) -> Result<()> {
    let [x, y, w, h] = rect;
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], WHITE.filled()))?;
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], BLACK.mix(0.6)))?;
    for (i, (name, (color, dashed))) in names.iter().zip(looks).enumerate() {
        let cy = y + 5 + style::LEGEND_ROW_PX * i as i32 + style::LEGEND_ROW_PX / 2;
        let stroke = color.stroke_width(style::LINE_PX);
        if *dashed {
            for (a, b) in [(8, 15), (20, 28)] {
                area.draw(&PathElement::new(vec![(x + a, cy), (x + b, cy)], stroke))?;
            }
        } else {
            area.draw(&PathElement::new(vec![(x + 8, cy), (x + 30, cy)], stroke))?;
        }
        area.draw(&Text::new(
            name.to_string(),
            (x + 38, cy - style::LEGEND_PX as i32 / 2 - 1),
            (style::FONT, style::LEGEND_PX).into_font(),
        ))?;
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
) -> Result<PanelLayout> {
    let (body, title_px) = titled(area, title)?;
    // Cells as wide as the smallest spacing of the grid.
    let step = |v: &[f64]| v.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min).min(1e9);
    let (dx, dy) = (
        step(xs).min(if xs.len() > 1 { f64::INFINITY } else { 1.0 }),
        step(ys).min(if ys.len() > 1 { f64::INFINITY } else { 1.0 }),
    );
    let x_range = (xs[0] - 0.5 * dx)..(xs[xs.len() - 1] + 0.5 * dx);
    let y_range = (ys[0] - 0.5 * dy)..(ys[ys.len() - 1] + 0.5 * dy);
    let (x_span, y_span) = (x_range.end - x_range.start, y_range.end - y_range.start);
    let values: Vec<f64> = xs.iter().flat_map(|&x| ys.iter().map(move |&y| value(x, y))).collect();
    let (lo, hi) = bounds(values.iter().copied());
    let mut chart = ChartBuilder::on(&body)
        .margin(10)
        .x_label_area_size(44)
        .y_label_area_size(tick_area_px(&body, (y_range.start, y_range.end))?)
        .build_cartesian_2d(x_range, y_range)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|v| tick(*v, x_span))
        .y_label_formatter(&|v| tick(*v, y_span))
        .label_style((style::FONT, style::LABEL_PX))
        .axis_desc_style((style::FONT, style::LABEL_PX))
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
                let text = dorsal_core::format::fixed(value(x, y), 1);
                let style = TextStyle::from((style::FONT, 11))
                    .color(&WHITE)
                    .pos(text_anchor::Pos::new(
                        text_anchor::HPos::Center,
                        text_anchor::VPos::Center,
                    ));
                chart.draw_series(std::iter::once(Text::new(text, (x, y), style)))?;
            }
        }
    }
    Ok(PanelLayout::without_legend(title, area, title_px))
}

/// Renders a figure of `rows × cols` panels into `path` (in the report's staging directory, which makes the whole
/// report atomic). A panel whose title does not fit or whose legend covers a line is an error, naming the figure.
pub fn figure(path: &Path, rows: usize, cols: usize, draw: &dyn Fn(&[Area]) -> Result<Vec<PanelLayout>>) -> Result<()> {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let root = BitMapBackend::new(path, style::FIGURE_PX).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((rows, cols));
    let layouts = draw(&panels)?;
    if let Some(problem) = layouts.iter().find_map(PanelLayout::problem) {
        return Err(ReportError::Write(format!("figure {name}: {problem}")));
    }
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
        let mut layouts = Vec::new();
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
            layouts.push(line_panel(
                panel,
                &format!("{} — 65 s", s.preset),
                "east y (m)",
                "north x (m)",
                &series,
                true,
            )?);
        }
        Ok(layouts)
    })
}

/// Fig. 15: the steady metrics against rudder angle, both models in each panel.
pub fn rudder_summary(path: &Path, studies: &[&Studies]) -> Result<()> {
    figure(path, 2, 2, &|panels| {
        let mut layouts = Vec::new();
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
            layouts.push(line_panel(panel, label, "rudder angle (deg)", label, &series, false)?);
        }
        Ok(layouts)
    })
}

/// Figs. 17–21: the steady force balance (Y and N by group) against rudder angle, one column per model.
pub fn force_balance(path: &Path, studies: &[&Studies]) -> Result<()> {
    figure(path, 2, studies.len(), &|panels| {
        let mut layouts = Vec::new();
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
                layouts.push(line_panel(
                    &panels[row * studies.len() + col],
                    &format!("{} — steady {unit}", s.preset),
                    "rudder angle (deg)",
                    unit,
                    &series,
                    false,
                )?);
            }
        }
        Ok(layouts)
    })
}

/// A 2 × 2 figure of metrics against rudder angle, one line for the bare vehicle and one per fin x (angle 0).
pub fn fin_location(path: &Path, s: &Studies, metrics: &[LabelledMetric; 4]) -> Result<()> {
    figure(path, 2, 2, &|panels| {
        let mut layouts = Vec::new();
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
            layouts.push(line_panel(
                panel,
                &format!("{} — {label}", s.preset),
                "rudder angle (deg)",
                label,
                &series,
                false,
            )?);
        }
        Ok(layouts)
    })
}

/// Figs. 30–37: heat maps over rudder × fin angle at the table's x.
pub fn fin_angle_maps(path: &Path, s: &Studies) -> Result<()> {
    let x = s.grid.table_x_m;
    let at = |r: f64, a: f64| s.finned_at(r, a, x).map(|row| row.metrics);
    figure(path, 2, 2, &|panels| {
        let mut layouts = Vec::new();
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
            layouts.push(heatmap_panel(
                panel,
                &format!("{}: {label}, fin x = {x} m", s.preset),
                "rudder angle (deg)",
                "fin angle (deg)",
                &s.grid.rudders_deg,
                &s.grid.fin_angles_deg,
                value.as_ref(),
            )?);
        }
        Ok(layouts)
    })
}

/// Figs. 43–44: yaw-rate histories at rudder 10°, bare and counter-rotated fin, both models.
pub fn yaw_rate_histories(path: &Path, studies: &[&Studies]) -> Result<()> {
    figure(path, 1, studies.len(), &|panels| {
        let mut layouts = Vec::new();
        for (panel, s) in panels.iter().zip(studies) {
            let series: Vec<Series> = s
                .yaw_rate_histories
                .iter()
                .map(|(n, p)| Series {
                    name: n.clone(),
                    points: p.clone(),
                })
                .collect();
            layouts.push(line_panel(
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
            )?);
        }
        Ok(layouts)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_legend_over_a_line_or_a_title_wider_than_its_panel_is_a_problem() {
        let fine = PanelLayout {
            title: "t".into(),
            panel_px: [0, 0, 400, 300],
            title_px: [10, 6, 100, 20],
            legend_px: Some([280, 8, 100, 40]),
            lines_under_legend: 0,
        };
        assert_eq!(fine.problem(), None);
        let covered = PanelLayout {
            lines_under_legend: 1,
            ..fine.clone()
        };
        assert!(covered.problem().unwrap().contains("covers 1"));
        let wide = PanelLayout {
            title_px: [-5, 6, 420, 20],
            ..fine
        };
        assert!(wide.problem().unwrap().contains("wider"));
    }

    #[test]
    fn a_legend_with_every_corner_crossed_goes_above_the_data() {
        // Lines along the bottom and the top of the data, and a diagonal: every corner and edge middle is crossed.
        let series = [
            ("bare", vec![(0.0, 0.0), (10.0, 0.0)]),
            ("with fin", vec![(0.0, 1.0), (10.0, 1.0)]),
            ("rudder", vec![(0.0, 0.0), (10.0, 1.0)]),
        ]
        .map(|(name, points)| Series {
            name: name.into(),
            points,
        });
        let dir = tempfile::tempdir().unwrap();
        let seen = std::cell::RefCell::new(None);
        figure(&dir.path().join("f.png"), 1, 1, &|panels| {
            let layout = line_panel(&panels[0], "every corner crossed", "x (m)", "y (m)", &series, false)?;
            *seen.borrow_mut() = Some(layout.clone());
            Ok(vec![layout])
        })
        .unwrap();
        let layout = seen.into_inner().unwrap();
        assert_eq!(layout.lines_under_legend, 0, "{layout:?}");
        let [_, legend_top, _, _] = layout.legend_px.unwrap();
        let [_, title_top, _, title_h] = layout.title_px;
        assert!(
            legend_top > title_top + title_h,
            "the legend is below the title: {layout:?}"
        );
        assert!(dir.path().join("f.png").exists());
    }

    #[test]
    fn the_encoders_debug_dump_becomes_its_plain_reason() {
        let dump = r#"backend error: Drawing backend error: ImageError(IoError(Custom { kind: Other, error: "No space left on device (os error 28)" }))"#;
        assert_eq!(super::plain_reason(dump), "No space left on device (os error 28)");
        assert_eq!(super::plain_reason("plain words\nmore"), "plain words");
    }
}
