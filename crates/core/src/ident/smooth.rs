//! Smoothed signals and their derivatives for the equation-error fit: a local quadratic least-squares fit about
//! each sample (Savitzky & Golay 1964, on any sample spacing) whose window never crosses a step of the input. A
//! rudder step makes v̇ and ṙ jump: a central difference or a window across it mixes two regimes and spoils the fit
//! by 15 % or more (`captive-tests-identification.md`), so the record is cut into segments at the input's steps.

/// A step of the input: a change between two samples of more than this fraction of the input's whole range.
const STEP_FRACTION: f64 = 0.25;

/// The segments `[start, end)` of a record between the input's steps.
pub fn segments(input: &[f64]) -> Vec<(usize, usize)> {
    let (min, max) = input.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &u| {
        (lo.min(u), hi.max(u))
    });
    let threshold = STEP_FRACTION * (max - min);
    let mut cuts = vec![0];
    if threshold > 0.0 {
        cuts.extend((1..input.len()).filter(|&i| (input[i] - input[i - 1]).abs() > threshold));
    }
    cuts.push(input.len());
    cuts.windows(2).map(|w| (w[0], w[1])).collect()
}

/// A signal's smoothed value and its first and second time derivatives at every sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothed {
    /// The fitted value.
    pub value: Vec<f64>,
    /// The first derivative (per s).
    pub rate: Vec<f64>,
    /// The second derivative (per s²).
    pub acceleration: Vec<f64>,
}

/// Fits `signal` at each sample by a quadratic in time over the samples within `half_width_s` in the same segment
/// (at least four: near a segment's ends the window is one-sided; a segment of fewer than four samples keeps its
/// values and zero derivatives).
pub fn smooth(time_s: &[f64], signal: &[f64], segments: &[(usize, usize)], half_width_s: f64) -> Smoothed {
    let n = signal.len();
    let mut out = Smoothed {
        value: signal.to_vec(),
        rate: vec![0.0; n],
        acceleration: vec![0.0; n],
    };
    for &(start, end) in segments {
        if end - start < 4 {
            continue;
        }
        for i in start..end {
            let (mut lo, mut hi) = (i, i + 1);
            while lo > start && time_s[i] - time_s[lo - 1] <= half_width_s {
                lo -= 1;
            }
            while hi < end && time_s[hi] - time_s[i] <= half_width_s {
                hi += 1;
            }
            // Widen a short or one-sided window to four samples within the segment.
            while hi - lo < 4 {
                if lo > start && (hi == end || time_s[i] - time_s[lo - 1] <= time_s[hi] - time_s[i]) {
                    lo -= 1;
                } else {
                    hi += 1;
                }
            }
            let [c0, c1, c2] = quadratic_fit(&time_s[lo..hi], &signal[lo..hi], time_s[i]);
            out.value[i] = c0;
            out.rate[i] = c1;
            out.acceleration[i] = 2.0 * c2;
        }
    }
    out
}

/// The least-squares quadratic c0 + c1·τ + c2·τ² through (t, y), τ = t − t0 (scaled for conditioning).
fn quadratic_fit(t: &[f64], y: &[f64], t0: f64) -> [f64; 3] {
    let scale = t
        .iter()
        .map(|&ti| (ti - t0).abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut normal = nalgebra::Matrix3::<f64>::zeros();
    let mut rhs = nalgebra::Vector3::<f64>::zeros();
    for (&ti, &yi) in t.iter().zip(y) {
        let s = (ti - t0) / scale;
        let basis = nalgebra::Vector3::new(1.0, s, s * s);
        normal += basis * basis.transpose();
        rhs += basis * yi;
    }
    let c = normal
        .lu()
        .solve(&rhs)
        .unwrap_or_else(|| nalgebra::Vector3::new(y[y.len() / 2], 0.0, 0.0));
    [c.x, c.y / scale, c.z / (scale * scale)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quadratic_is_fitted_exactly_and_a_step_cuts_the_record() {
        let t: Vec<f64> = (0..200).map(|i| 0.05 * i as f64).collect();
        let y: Vec<f64> = t.iter().map(|t| 1.0 + 2.0 * t - 0.5 * t * t).collect();
        let s = smooth(&t, &y, &[(0, 200)], 0.5);
        for i in [0, 57, 199] {
            assert!((s.value[i] - y[i]).abs() < 1e-9);
            assert!((s.rate[i] - (2.0 - t[i])).abs() < 1e-9);
            assert!((s.acceleration[i] + 1.0).abs() < 1e-9);
        }
        let input: Vec<f64> = (0..10).map(|i| if (3..6).contains(&i) { 1.0 } else { 0.0 }).collect();
        assert_eq!(segments(&input), vec![(0, 3), (3, 6), (6, 10)]);
        assert_eq!(segments(&[0.0; 5]), vec![(0, 5)]);
    }
}
