//! Gauss–Legendre quadrature on composite intervals: the strip-theory and cross-flow integrals along the hull.

/// Nodes and weights of an n-point Gauss–Legendre rule on [−1, 1] (Newton iteration on Pₙ).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    assert!(n >= 1, "a quadrature rule needs at least one node");
    let mut rule = Vec::with_capacity(n);
    for i in 0..n {
        // Tricomi's initial guess for the i-th root, then Newton on the three-term recurrence.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut derivative = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { x } else { p1 };
            let pn_minus_1 = if n == 1 { 1.0 } else { p0 };
            derivative = n as f64 * (x * pn - pn_minus_1) / (x * x - 1.0);
            let dx = pn / derivative;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
        rule.push((x, weight));
    }
    rule
}

/// Nodes `(x, weight)` of a composite Gauss–Legendre rule over `[start, end]`, split at every breakpoint
/// inside it (kinks of the integrand), with `nodes_per_piece` nodes in each piece.
pub fn composite_nodes(start: f64, end: f64, breakpoints: &[f64], nodes_per_piece: usize) -> Vec<(f64, f64)> {
    let mut cuts: Vec<f64> = std::iter::once(start)
        .chain(breakpoints.iter().copied().filter(|&b| b > start && b < end))
        .chain(std::iter::once(end))
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    // The model's integrals all use the same rule: compute it once per process.
    static DEFAULT_RULE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    let computed;
    let rule: &[(f64, f64)] = if nodes_per_piece == DEFAULT_NODES {
        DEFAULT_RULE.get_or_init(|| gauss_legendre(DEFAULT_NODES))
    } else {
        computed = gauss_legendre(nodes_per_piece);
        &computed
    };
    let mut nodes = Vec::with_capacity(rule.len() * (cuts.len() - 1));
    for piece in cuts.windows(2) {
        let (lo, hi) = (piece[0], piece[1]);
        let half = 0.5 * (hi - lo);
        let mid = 0.5 * (hi + lo);
        nodes.extend(rule.iter().map(|&(t, w)| (mid + half * t, half * w)));
    }
    nodes
}

/// Nodes per piece of [`integrate`].
const DEFAULT_NODES: usize = 24;

/// ∫ f(x) dx over `[start, end]` with a composite rule split at `breakpoints`.
pub fn integrate(start: f64, end: f64, breakpoints: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    if end <= start {
        return 0.0;
    }
    composite_nodes(start, end, breakpoints, DEFAULT_NODES)
        .iter()
        .map(|&(x, w)| w * f(x))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_integrates_polynomials_exactly() {
        let rule = gauss_legendre(5);
        // Exact for degree ≤ 9: ∫x⁸ dx over [−1, 1] = 2/9.
        let value: f64 = rule.iter().map(|&(x, w)| w * x.powi(8)).sum();
        assert!((value - 2.0 / 9.0).abs() < 1e-14);
        let total_weight: f64 = rule.iter().map(|&(_, w)| w).sum();
        assert!((total_weight - 2.0).abs() < 1e-14);
    }

    #[test]
    fn composite_rule_handles_kinks() {
        // ∫|x| over [−1, 2] = 0.5 + 2 = 2.5, exact when split at the kink.
        let value = integrate(-1.0, 2.0, &[0.0], f64::abs);
        assert!((value - 2.5).abs() < 1e-13);
        assert!((integrate(0.0, std::f64::consts::PI, &[], f64::sin) - 2.0).abs() < 1e-13);
    }
}
