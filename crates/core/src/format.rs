//! Numbers as a student reads them, for every readout and axis of the lab, the web page, the report and the
//! command line's text: no `NaN` or `inf` (an undefined value reads "—"), no negative zero (a value that rounds to
//! zero has no sign), and digits that fit the quantity; and a number of a list or range text read back.

/// What an undefined value reads (a difference of two zeros, a metric not reached).
pub const UNDEFINED: &str = "—";

/// `text` (a formatted number) without the sign of a value that rounded to zero ("-0.00" → "0.00").
fn unsigned_zero(text: String) -> String {
    let digits = text.trim_start_matches(['-', '+']);
    if digits.chars().all(|c| c == '0' || c == '.') {
        digits.to_string()
    } else {
        text
    }
}

/// One number of a list or range text (`25:-25:2.5`, `0,0.15`): a finite number, or an error that quotes the
/// part.
pub fn parse_finite(part: &str) -> Result<f64, String> {
    let v: f64 = part.trim().parse().map_err(|_| format!("`{part}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{part}` is not a finite number"))
    }
}

/// `v` with `decimals` decimals; "—" when not finite.
pub fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return UNDEFINED.to_string();
    }
    unsigned_zero(format!("{v:.decimals$}"))
}

/// `v` with the fewest decimals in `decimals` that show it exactly (to 1e-9 of a unit of the last), else the most:
/// a slider's readout (`0.15`, `10.0`, `0.0062`), a zero unsigned; "—" when not finite.
pub fn readout(v: f64, decimals: std::ops::RangeInclusive<usize>) -> String {
    let (fewest, most) = (*decimals.start(), *decimals.end().max(decimals.start()));
    let shown = (fewest..=most)
        .find(|&d| {
            let scale = 10f64.powi(d as i32);
            ((v * scale).round() - v * scale).abs() < 1e-9
        })
        .unwrap_or(most);
    fixed(v, shown)
}

/// `v` with `decimals` decimals and its sign (+ or -), a zero unsigned; "—" when not finite.
pub fn signed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return UNDEFINED.to_string();
    }
    unsigned_zero(format!("{v:+.decimals$}"))
}

/// `v` to `digits` significant figures (at least 1; decimals only as many as they need, an exponent outside
/// 1e-3 … 1e6); zero as "0"; "—" when not finite.
pub fn significant(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return UNDEFINED.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let digits = digits.max(1);
    let magnitude = v.abs().log10().floor();
    if !(-3.0..6.0).contains(&magnitude) {
        return unsigned_zero(format!("{v:.*e}", digits - 1));
    }
    let decimals = (digits as f64 - 1.0 - magnitude).max(0.0) as usize;
    fixed(v, decimals)
}

/// `v` with its unit, or "—" (without the unit) when `v` is None or not finite.
pub fn with_unit(v: Option<f64>, decimals: usize, unit: &str) -> String {
    match v.filter(|v| v.is_finite()) {
        Some(v) if unit.is_empty() => fixed(v, decimals),
        Some(v) => format!("{} {unit}", fixed(v, decimals)),
        None => UNDEFINED.to_string(),
    }
}

/// The change of `value` from `base` in percent; None where it is undefined: a base that reads as zero at the
/// readout's `resolution` (the yaw rates of a vehicle going straight with and without its fin: a difference of two
/// zeros), or a result that is not finite.
pub fn change_pct(value: f64, base: f64, resolution: f64) -> Option<f64> {
    let pct = 100.0 * (value / base - 1.0);
    (base.abs() > resolution && base != 0.0 && pct.is_finite()).then_some(pct)
}

/// An axis range that shows `lo ..= hi` and spans at least `min_span` (centred on the data): a quantity that only
/// wanders by integrator noise (1e-13 of a steady speed) reads as a flat line on a few units of its last digit,
/// not as noise magnified to the axis's height.
pub fn axis_range(lo: f64, hi: f64, min_span: f64) -> (f64, f64) {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if hi - lo >= min_span {
        return (lo, hi);
    }
    let mid = 0.5 * (lo + hi);
    (mid - 0.5 * min_span, mid + 0.5 * min_span)
}

/// `text` (a summary, a report) with every number that reads as a signed zero unsigned ("-0.000 deg" → "0.000
/// deg", "(+0.0 %)" → "(0.0 %)") and every `NaN`, `inf` or `-inf` read as "—": the one pass that the command
/// line's text and the report's Markdown go through, so that no formatting site can show a student either.
pub fn tidy_numbers(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let starts_token = |i: usize| i == 0 || !(chars[i - 1].is_alphanumeric() || matches!(chars[i - 1], '.' | '_'));
    let mut i = 0;
    while i < chars.len() {
        if starts_token(i) {
            if matches!(chars[i], '-' | '+' | '−') {
                let end = (i + 1..chars.len())
                    .find(|&j| !matches!(chars[j], '0' | '.'))
                    .unwrap_or(chars.len());
                let zero = end > i + 1 && chars[i + 1] == '0';
                let ends = chars.get(end).is_none_or(|c| !(c.is_ascii_digit() || *c == 'e'));
                if zero && ends {
                    out.extend(&chars[i + 1..end]);
                    i = end;
                    continue;
                }
            }
            let word = ["-inf", "−inf", "inf", "NaN"].into_iter().find(|w| {
                let n = w.chars().count();
                chars.len() >= i + n
                    && chars[i..i + n].iter().copied().eq(w.chars())
                    && chars.get(i + n).is_none_or(|c| !c.is_alphanumeric())
            });
            if let Some(w) = word {
                out.push_str(UNDEFINED);
                i += w.chars().count();
                continue;
            }
        }
        out.push(chars[i]);
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_readout_shows_the_fewest_decimals_that_hold_the_value_and_no_negative_zero() {
        assert_eq!(readout(0.15, 1..=6), "0.15");
        assert_eq!(readout(10.0, 1..=6), "10.0");
        assert_eq!(readout(-1e-12, 0..=3), "0");
        assert_eq!(readout(-0.0004, 1..=3), "0.000");
        assert_eq!(readout(1.0 / 3.0, 0..=4), "0.3333");
        assert_eq!(readout(f64::NAN, 0..=2), UNDEFINED);
    }

    use super::*;

    #[test]
    fn no_negative_zero_and_no_nan() {
        assert_eq!(fixed(-0.0, 3), "0.000");
        assert_eq!(fixed(-0.00004, 3), "0.000");
        assert_eq!(fixed(-0.0006, 3), "-0.001");
        assert_eq!(fixed(f64::NAN, 2), "—");
        assert_eq!(fixed(f64::INFINITY, 2), "—");
        assert_eq!(signed(0.04, 1), "0.0");
        assert_eq!(signed(-0.04, 1), "0.0");
        assert_eq!(signed(1.25, 1), "+1.2");
        assert_eq!(signed(-3.0, 2), "-3.00");
        assert_eq!(signed(f64::NAN, 1), "—");
    }

    #[test]
    fn significant_figures_fit_the_quantity() {
        assert_eq!(significant(4.96727, 4), "4.967");
        assert_eq!(significant(-0.0, 4), "0");
        assert_eq!(significant(123.456, 4), "123.5");
        assert_eq!(significant(21846.7, 4), "21847");
        assert_eq!(significant(1.5e-5, 4), "1.500e-5");
        assert_eq!(significant(-0.012345, 3), "-0.0123");
        assert_eq!(significant(f64::NEG_INFINITY, 3), "—");
    }

    #[test]
    fn an_undefined_change_is_none() {
        assert_eq!(change_pct(0.0, 0.0, 0.0), None);
        assert_eq!(change_pct(1.0, 0.0, 0.0), None);
        assert_eq!(change_pct(2e-17, 1e-17, 5e-4), None, "integrator noise is zero");
        assert!((change_pct(1.1, 1.0, 5e-4).unwrap() - 10.0).abs() < 1e-9);
        assert_eq!(with_unit(None, 2, "m"), "—");
        assert_eq!(with_unit(Some(f64::NAN), 2, "m"), "—");
        assert_eq!(with_unit(Some(-0.001), 2, "m"), "0.00 m");
    }

    #[test]
    fn text_loses_its_signed_zeros_and_undefined_numbers() {
        assert_eq!(
            tidy_numbers("drift angle      -0.000 deg"),
            "drift angle      0.000 deg"
        );
        assert_eq!(
            tidy_numbers("2.91 → 2.91 (-0.0 %) | +0 | -0.0000 |"),
            "2.91 → 2.91 (0.0 %) | 0 | 0.0000 |"
        );
        assert_eq!(
            tidy_numbers("radius inf m (U/r), yaw NaN, -inf"),
            "radius — m (U/r), yaw —, —"
        );
        let kept = "-0.5 -0.05 x-0 2026-12-18 --rudder 0 information infer 1.5e-0 0:0.4:0.1 −3";
        assert_eq!(tidy_numbers(kept), kept);
    }

    #[test]
    fn an_axis_spans_at_least_its_minimum() {
        let speed = 1.439_014_884_373_83;
        let (lo, hi) = axis_range(speed - 1e-13, speed + 1e-13, 0.01);
        assert!((hi - lo - 0.01).abs() < 1e-12 && lo < speed && speed < hi);
        assert_eq!(axis_range(0.0, 2.0, 0.01), (0.0, 2.0));
        assert_eq!(axis_range(2.0, 0.0, 0.01), (0.0, 2.0));
    }
}
