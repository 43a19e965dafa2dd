//! The one style of the report's figures (plotters): sizes and fonts, a colour per configuration shared with the
//! lab ([`crate::style`]: the bare vehicle as the lab's ghost, the vehicle with its fin as the lab's vehicle), titles
//! fitted to their panel, tick labels through [`dorsal_core::format`], and the legend placed where the data is not.

use plotters::style::RGBColor;

/// Figure size (px): every figure is 1400 × 1000.
pub const FIGURE_PX: (u32, u32) = (1400, 1000);

/// The font family of every text.
pub const FONT: &str = "sans-serif";

/// The largest title size (px); a title that does not fit its panel is set smaller, down to [`MIN_TITLE_PX`].
pub const TITLE_PX: u32 = 20;

/// The smallest title size (px).
pub const MIN_TITLE_PX: u32 = 12;

/// Tick labels and axis descriptions (px).
pub const LABEL_PX: u32 = 15;

/// Legend text (px) and the height of one legend row (px).
pub const LEGEND_PX: u32 = 14;

/// The height of one legend row (px).
pub const LEGEND_ROW_PX: i32 = 18;

/// The space kept between a legend and the plotting area's edge (px).
pub const LEGEND_INSET_PX: i32 = 8;

/// Line width of a series (px).
pub const LINE_PX: u32 = 2;

/// The colour of the bare vehicle (the lab's ghost, sRGB).
pub const BARE: RGBColor = rgb(crate::style::GHOST_COLOR);

/// The colour of the vehicle with its dorsal fin (the lab's vehicle and trail, sRGB).
pub const WITH_FIN: RGBColor = rgb(crate::style::VEHICLE_COLOR);

/// The colours of other series, in order (Okabe–Ito, colour-blind safe, without the two above's hues).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 0, 0),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(213, 94, 0),
    RGBColor(0, 114, 178),
    RGBColor(120, 120, 120),
    RGBColor(240, 200, 40),
];

const fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// What a series shows, as its name says: the bare vehicle ("bare", "…, bare", "without fin", "fin never"), the
/// vehicle with its fin ("fin", "…, fin", "with fin", "fin always"), or something else.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Configuration {
    /// Without the dorsal fin.
    Bare,
    /// With the dorsal fin.
    WithFin,
    /// Another series (a rudder angle, a fin position, a guidance law).
    Other,
}

/// The configuration a series' name says.
pub fn configuration(name: &str) -> Configuration {
    let n = name.to_lowercase();
    if n == "bare" || n.ends_with(", bare") || n.starts_with("bare") || n.contains("without fin") || n == "fin never" {
        Configuration::Bare
    } else if n == "fin" || n.ends_with(", fin") || n.contains("with fin") || n == "fin always" {
        Configuration::WithFin
    } else {
        Configuration::Other
    }
}

/// The colour and dash of each series of a panel: the configuration's colour (others from the palette in turn);
/// a series whose colour an earlier one has is dashed.
pub fn looks(names: &[&str]) -> Vec<(RGBColor, bool)> {
    let mut next = 0;
    let mut seen: Vec<RGBColor> = Vec::new();
    names
        .iter()
        .map(|name| {
            let color = match configuration(name) {
                Configuration::Bare => BARE,
                Configuration::WithFin => WITH_FIN,
                Configuration::Other => {
                    next += 1;
                    PALETTE[(next - 1) % PALETTE.len()]
                }
            };
            let dashed = seen.contains(&color);
            seen.push(color);
            (color, dashed)
        })
        .collect()
}

/// The decimals a tick label needs on an axis spanning `span` with about `ticks` labels (the tick step's last
/// digit: plotters puts ticks on steps of 1, 2 or 5 × 10ᵏ).
pub fn tick_decimals(span: f64, ticks: usize) -> usize {
    let step = (span / ticks.max(1) as f64).abs();
    if !(step.is_finite() && step > 0.0) {
        return 2;
    }
    (-step.log10().floor()).clamp(0.0, 12.0) as usize
}

/// A rectangle in pixels: left, top, width, height.
pub type PixelRect = [i32; 4];

/// Whether the segment from `a` to `b` (px) passes within `rect`.
fn segment_meets(a: (i32, i32), b: (i32, i32), rect: PixelRect) -> bool {
    let [x, y, w, h] = rect;
    let inside = |p: (f64, f64)| p.0 >= x as f64 && p.0 <= (x + w) as f64 && p.1 >= y as f64 && p.1 <= (y + h) as f64;
    let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
    let steps = (dx.abs().max(dy.abs()) / 2.0).ceil().max(1.0) as usize;
    (0..=steps).any(|i| {
        let t = i as f64 / steps as f64;
        inside((a.0 as f64 + t * dx, a.1 as f64 + t * dy))
    })
}

/// How many of the drawn lines (each a polyline in pixels) pass within `rect`, grown by `margin` px.
pub fn lines_within(lines: &[Vec<(i32, i32)>], rect: PixelRect, margin: i32) -> usize {
    let grown = [
        rect[0] - margin,
        rect[1] - margin,
        rect[2] + 2 * margin,
        rect[3] + 2 * margin,
    ];
    lines
        .iter()
        .filter(|line| match line.len() {
            0 => false,
            1 => segment_meets(line[0], line[0], grown),
            _ => line.windows(2).any(|s| segment_meets(s[0], s[1], grown)),
        })
        .count()
}

/// Where a legend of `size` (px) goes in a plotting area of `area` (px) over `lines` (px, relative to the area): the
/// first of the corners (upper right, upper left, lower right, lower left) and the middles of the top and bottom
/// edges that no line passes within; None when every one is crossed.
pub fn legend_place(area: (i32, i32), size: (i32, i32), lines: &[Vec<(i32, i32)>]) -> Option<PixelRect> {
    let (w, h) = area;
    let (lw, lh) = size;
    let i = LEGEND_INSET_PX;
    let (left, right, centre) = (i, w - lw - i, (w - lw) / 2);
    let (top, bottom) = (i, h - lh - i);
    [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (centre, top),
        (centre, bottom),
    ]
    .into_iter()
    .map(|(x, y)| [x, y, lw, lh])
    .find(|rect| rect[0] >= 0 && rect[1] >= 0 && lines_within(lines, *rect, 4) == 0)
}

/// The top of a value range raised so that a band of `band_px` at the top of a plotting area `height_px` tall lies
/// above the data (the legend's room when every corner is crossed).
pub fn headroom(lo: f64, hi: f64, band_px: i32, height_px: i32) -> f64 {
    let f = (band_px as f64 / height_px.max(band_px + 1) as f64).min(0.6);
    hi + (hi - lo) * f / (1.0 - f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configurations_keep_their_colour_and_repeat_dashed() {
        assert_eq!(configuration("bare"), Configuration::Bare);
        assert_eq!(configuration("fast, bare"), Configuration::Bare);
        assert_eq!(configuration("slow, with fin"), Configuration::WithFin);
        assert_eq!(configuration("fin x = 0.3 m"), Configuration::Other);
        assert_eq!(configuration("heading change, fin"), Configuration::WithFin);
        assert_eq!(configuration("fin in the turns"), Configuration::Other);
        let l = looks(&["slow, with fin", "fast, with fin", "slow, bare", "fast, bare", "LOS"]);
        assert_eq!(l[0], (WITH_FIN, false));
        assert_eq!(l[1], (WITH_FIN, true));
        assert_eq!(l[2], (BARE, false));
        assert_eq!(l[3], (BARE, true));
        assert_eq!(l[4], (PALETTE[0], false));
    }

    #[test]
    fn the_legend_goes_where_no_line_is() {
        // A line along the top: the legend goes to a lower corner.
        let top = vec![vec![(0, 20), (400, 20)]];
        assert_eq!(legend_place((400, 300), (100, 40), &top), Some([292, 252, 100, 40]));
        // A rising diagonal crosses the upper right and the lower left: the upper left is free.
        let rising = vec![vec![(0, 300), (400, 0)]];
        assert_eq!(legend_place((400, 300), (100, 40), &rising), Some([8, 8, 100, 40]));
        // Lines through every place: none.
        let crossed = vec![vec![(0, 20), (400, 20)], vec![(0, 280), (400, 280)]];
        assert_eq!(legend_place((400, 300), (100, 40), &crossed), None);
        // The headroom that frees the top band: a 60 px band of 300 px over data 0..1 raises the top to 1.25.
        assert!((headroom(0.0, 1.0, 60, 300) - 1.25).abs() < 1e-12);
    }

    #[test]
    fn tick_labels_need_the_steps_decimals() {
        assert_eq!(tick_decimals(1.2, 8), 1);
        assert_eq!(tick_decimals(0.0003, 8), 5);
        assert_eq!(tick_decimals(400.0, 8), 0);
    }
}
