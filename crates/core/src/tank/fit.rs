//! The tank's analysis, one documented procedure (ITTC 7.5-02-06-02 leaves the choice open):
//!
//! - **static tests**: each load fitted over the conditions by least squares to c0 + c1·x + c2·x|x| + c3·x³ (the
//!   constant of the trim, the slope wanted, the hull's cross-flow drag, the fins' sin α and the Munk terms'
//!   curvature); the derivative is c1, its standard error from the residual variance RSS/(n − 4) and (AᵀA)⁻¹;
//! - **PMM tests**: over whole cycles of the phase ωt, the first harmonic F = F0 + Fc·cos ωt + Fs·sin ωt
//!   (Fc = (2/n)ΣF cos ωt, Fs = (2/n)ΣF sin ωt, exact for whole cycles sampled evenly); the residual is what the
//!   first harmonic leaves (the nonlinear terms' higher harmonics), and the standard error of Fc and Fs is
//!   σ·√(2/n), the residual taken as white.

use nalgebra::{DMatrix, DVector};

/// A static test's fit of one load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolynomialFit {
    /// c1: the slope at x = 0.
    pub slope: f64,
    /// Its standard error.
    pub slope_std_error: f64,
    /// The rms of the residual.
    pub residual_rms: f64,
}

/// Fits `ys` against `xs` (at least five points, not all at one x) to c0 + c1·x + c2·x|x| + c3·x³.
pub fn odd_polynomial(xs: &[f64], ys: &[f64]) -> PolynomialFit {
    let n = xs.len();
    // Scaled by the largest |x| so that the four columns are alike in size.
    let scale = xs.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    let a = DMatrix::from_fn(n, 4, |i, j| {
        let x = xs[i] / scale;
        [1.0, x, x * x.abs(), x * x * x][j]
    });
    let b = DVector::from_column_slice(ys);
    let normal = a.transpose() * &a;
    let inverse = normal.clone().try_inverse().unwrap_or_else(|| DMatrix::zeros(4, 4));
    let c = &inverse * (a.transpose() * &b);
    let residual = &b - &a * &c;
    let rss = residual.norm_squared();
    let variance = rss / (n.saturating_sub(4)).max(1) as f64;
    PolynomialFit {
        slope: c[1] / scale,
        slope_std_error: (variance * inverse[(1, 1)]).max(0.0).sqrt() / scale,
        residual_rms: (rss / n as f64).sqrt(),
    }
}

/// The first harmonic of one load over whole cycles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// F0: the mean.
    pub mean: f64,
    /// Fc: the amplitude in phase with cos ωt.
    pub cosine: f64,
    /// Fs: the amplitude in phase with sin ωt.
    pub sine: f64,
    /// The rms of what the first harmonic leaves.
    pub residual_rms: f64,
    /// The standard error of Fc and of Fs.
    pub std_error: f64,
}

/// The first harmonic of `values` at the phases `phases` (ωt, rad; whole cycles, evenly sampled).
pub fn first_harmonic(phases: &[f64], values: &[f64]) -> Harmonic {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let cosine = 2.0 / n * phases.iter().zip(values).map(|(p, f)| f * p.cos()).sum::<f64>();
    let sine = 2.0 / n * phases.iter().zip(values).map(|(p, f)| f * p.sin()).sum::<f64>();
    let rss: f64 = phases
        .iter()
        .zip(values)
        .map(|(p, f)| (f - mean - cosine * p.cos() - sine * p.sin()).powi(2))
        .sum();
    let residual_rms = (rss / n).sqrt();
    Harmonic {
        mean,
        cosine,
        sine,
        residual_rms,
        std_error: residual_rms * (2.0 / n).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_polynomial_of_the_fitted_form_is_recovered_and_noise_gives_its_error() {
        let xs: Vec<f64> = (0..21).map(|k| -0.1 + 0.01 * k as f64).collect();
        let ys: Vec<f64> = xs
            .iter()
            .map(|x| 2.0 - 64.0 * x + 300.0 * x * x.abs() - 50.0 * x * x * x)
            .collect();
        let fit = odd_polynomial(&xs, &ys);
        assert!((fit.slope + 64.0).abs() < 1e-9, "{}", fit.slope);
        assert!(fit.residual_rms < 1e-10 && fit.slope_std_error < 1e-8);
        // An even term it does not model leaves a residual and a nonzero error.
        let bent: Vec<f64> = xs.iter().zip(&ys).map(|(x, y)| y + 1000.0 * x.powi(4)).collect();
        let fit = odd_polynomial(&xs, &bent);
        assert!(fit.residual_rms > 1e-4 && fit.slope_std_error > 0.0);
    }

    #[test]
    fn the_first_harmonic_of_a_sampled_sinusoid_is_exact_over_whole_cycles() {
        let phases: Vec<f64> = (0..600).map(|k| std::f64::consts::TAU * k as f64 / 200.0).collect();
        let values: Vec<f64> = phases
            .iter()
            .map(|p| 1.5 + 3.0 * p.cos() - 0.7 * p.sin() + 0.2 * (3.0 * p).cos())
            .collect();
        let h = first_harmonic(&phases, &values);
        assert!((h.mean - 1.5).abs() < 1e-12 && (h.cosine - 3.0).abs() < 1e-12 && (h.sine + 0.7).abs() < 1e-12);
        // The third harmonic is the residual: rms 0.2/√2.
        assert!((h.residual_rms - 0.2 / 2f64.sqrt()).abs() < 1e-12, "{}", h.residual_rms);
    }
}
