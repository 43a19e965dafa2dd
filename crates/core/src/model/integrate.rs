//! Time integration: adaptive Dormand–Prince 5(4) in segments with dense output for sampling and event location (as MATLAB's
//! ode45, which the thesis uses with abs/rel tolerance 1e-6), and fixed-step classical RK4 for real-time stepping.

/// Absolute and relative error tolerances of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Absolute tolerance (state units).
    pub absolute: f64,
    /// Relative tolerance (dimensionless).
    pub relative: f64,
}

impl Default for Tolerances {
    /// 1e-6 / 1e-6, the thesis's ode45 setting.
    fn default() -> Self {
        Self {
            absolute: 1e-6,
            relative: 1e-6,
        }
    }
}

/// Work done by one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The solution blew up, left the admissible range or needed an ever smaller step.
    #[error("simulation diverged at t = {time_s:.4} s ({reason}); state = {state:?}")]
    Diverged {
        /// Simulation time of the last good state (s).
        time_s: f64,
        /// The last good state.
        state: Vec<f64>,
        /// What went wrong.
        reason: String,
    },
}

/// Settings of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DormandPrince {
    /// Error tolerances.
    pub tolerances: Tolerances,
    /// Largest admissible magnitude of any state component; beyond it the run is declared diverged.
    pub state_limit: f64,
    /// Largest number of steps before giving up.
    pub max_steps: usize,
}

impl Default for DormandPrince {
    fn default() -> Self {
        Self {
            tolerances: Tolerances::default(),
            state_limit: 1e6,
            max_steps: 1_000_000,
        }
    }
}

// Butcher tableau of Dormand & Prince (1980), with Hairer's dense-output coefficients.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// y + h·Σ aᵢ·kᵢ for one stage.
fn stage<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for &(a, k) in terms {
        for i in 0..N {
            out[i] += h * a * k[i];
        }
    }
    out
}

/// One accepted step's continuous extension over [t, t + h]: Hairer's 4th-order dense output of DOPRI5, its
/// coefficients built once per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseStep<const N: usize> {
    /// Start of the step (s).
    pub start_s: f64,
    /// Step size h (s).
    pub size_s: f64,
    /// The state at the start.
    pub start: [f64; N],
    /// The state at the end (the 5th-order solution).
    pub end: [f64; N],
    /// Hairer's continuous-extension coefficients r₂…r₅.
    pub coefficients: [[f64; N]; 4],
    /// The integrator at this step's start, before its first attempt: a later call may go on from there.
    pub stepper: Stepper<N>,
}

impl<const N: usize> DenseStep<N> {
    /// The step from `span` = (its start (s), its size (s)) and `states` = (its start, its end), with its dense
    /// output's coefficients from the stages `k` = [k1, k3, k4, k5, k6, k7] (k2 has no dense weight).
    fn of_stages(span: (f64, f64), states: ([f64; N], [f64; N]), k: [&[f64; N]; 6], stepper: Stepper<N>) -> Self {
        let ((t, h), (y, y_new)) = (span, states);
        let [k1, k3, k4, k5, k6, k7] = k;
        let mut coefficients = [[0.0; N]; 4];
        for i in 0..N {
            let r2 = y_new[i] - y[i];
            let r3 = h * k1[i] - r2;
            coefficients[0][i] = r2;
            coefficients[1][i] = r3;
            coefficients[2][i] = r2 - h * k7[i] - r3;
            coefficients[3][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        Self {
            start_s: t,
            size_s: h,
            start: y,
            end: y_new,
            coefficients,
            stepper,
        }
    }
}

impl<const N: usize> DenseStep<N> {
    /// End of the step (s).
    pub fn end_s(&self) -> f64 {
        self.start_s + self.size_s
    }

    /// The interpolated state at time t inside the step: y + θ(r₂ + (1 − θ)(r₃ + θ(r₄ + (1 − θ)r₅))), θ = (t − t₀)/h.
    pub fn state_at(&self, t: f64) -> [f64; N] {
        let theta = ((t - self.start_s) / self.size_s).clamp(0.0, 1.0);
        let c = &self.coefficients;
        let mut out = [0.0; N];
        for (i, value) in out.iter_mut().enumerate() {
            let [r2, r3, r4, r5] = [c[0][i], c[1][i], c[2][i], c[3][i]];
            *value = self.start[i] + theta * (r2 + (1.0 - theta) * (r3 + theta * (r4 + (1.0 - theta) * r5)));
        }
        out
    }
}

/// What the caller of [`DormandPrince::integrate_segment`] wants after an accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepVerdict {
    /// Go on to the next step.
    Continue,
    /// End the segment at this time inside the step just taken (an event located on the dense output).
    StopAt(f64),
}

/// Where a segment ended: its time and state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentEnd<const N: usize> {
    /// End time (s).
    pub time_s: f64,
    /// State there.
    pub state: [f64; N],
    /// Where its last step began, when that step was cut short to land on `t_end`: a later call may go on from
    /// there towards a farther end exactly as one call to that end would have.
    pub last_step: Option<Stepper<N>>,
}

impl<const N: usize> SegmentEnd<N> {
    /// A segment that ended at (t, y) inside a step (or before any), with nothing to resume.
    fn at(time_s: f64, state: [f64; N]) -> Self {
        Self {
            time_s,
            state,
            last_step: None,
        }
    }
}

/// The integrator at the start of a step: the time, the state, the step size it is about to try and its step
/// controller's memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepper<const N: usize> {
    /// Time (s).
    pub t: f64,
    /// State.
    pub y: [f64; N],
    /// The step size it tries first (s).
    pub h: f64,
    /// The previous accepted step's error norm (the PI controller's memory).
    pub previous_err: f64,
    /// Whether the previous attempt was rejected.
    pub rejected_last: bool,
}

impl DormandPrince {
    /// Integrates ẏ = f(t, y) from (t0, y0) towards t_end, handing every accepted step's dense output to `on_step`,
    /// which may stop the segment at a time inside that step. The error norm is the RMS over the components whose
    /// `error_weight` is true (the others are integrated but do not steer the step size). Each call starts afresh
    /// (a new first stage, no first-same-as-last reuse), so a discontinuity belongs between two calls; with
    /// `resume` (a [`SegmentEnd::last_step`] of an earlier call) it goes on from that step instead, as if the
    /// earlier call had been given this `t_end`.
    #[allow(clippy::too_many_arguments)]
    pub fn integrate_segment<const N: usize>(
        &self,
        f: impl Fn(f64, &[f64; N]) -> [f64; N],
        t0: f64,
        y0: [f64; N],
        resume: Option<Stepper<N>>,
        t_end: f64,
        error_weight: &[bool; N],
        stats: &mut Stats,
        mut on_step: impl FnMut(&DenseStep<N>) -> StepVerdict,
    ) -> Result<SegmentEnd<N>, IntegrationError> {
        let tol = self.tolerances;
        let (t0, y0) = resume.map_or((t0, y0), |r| (r.t, r.y));
        let mut k1 = f(t0, &y0);
        stats.evaluations += 1;
        if y0.iter().chain(k1.iter()).any(|v| !v.is_finite()) {
            return Err(diverged(t0, &y0, "non-finite initial state or derivative"));
        }
        let span = t_end - t0;
        if span <= 0.0 {
            return Ok(SegmentEnd::at(t0, y0));
        }
        // The step now tried (its start, size and controller memory); kept whole at each step's first attempt.
        let mut now = resume.unwrap_or(Stepper {
            t: t0,
            y: y0,
            h: initial_step_s(&tol, error_weight, &y0, &k1, span),
            previous_err: 1e-4,
            rejected_last: false,
        });
        let max_steps = stats.accepted_steps + stats.rejected_steps + self.max_steps;
        // The first attempt from each step's start, kept when it is cut short to land on t_end.
        let (mut fresh, mut last_step, mut started) = (true, None, now);
        while now.t < t_end {
            if stats.accepted_steps + stats.rejected_steps >= max_steps {
                return Err(diverged(now.t, &now.y, "too many steps"));
            }
            let last = now.t + now.h >= t_end;
            if fresh {
                started = now;
                if last {
                    last_step = Some(now);
                }
            }
            fresh = false;
            let h = if last { t_end - now.t } else { now.h };
            let (y_new, [k3, k4, k5, k6, k7]) = stages(&f, now.t, &now.y, h, &k1);
            stats.evaluations += 6;
            let err = self.error_norm(error_weight, h, &now.y, &y_new, [&k1, &k3, &k4, &k5, &k6, &k7]);
            let finite = err.is_finite() && y_new.iter().chain(k7.iter()).all(|v| v.is_finite());
            if !finite || err > 1.0 {
                stats.rejected_steps += 1;
                now.reject(h, err, finite)?;
                continue;
            }
            stats.accepted_steps += 1;
            if y_new.iter().any(|v| v.abs() > self.state_limit) {
                return Err(diverged(now.t, &now.y, "state exceeded its admissible range"));
            }
            let dense = DenseStep::of_stages((now.t, h), (now.y, y_new), [&k1, &k3, &k4, &k5, &k6, &k7], started);
            if let StepVerdict::StopAt(t_stop) = on_step(&dense) {
                let t_stop = t_stop.clamp(now.t, now.t + h);
                return Ok(SegmentEnd::at(t_stop, dense.state_at(t_stop)));
            }
            let factor = step_factor(err, now.previous_err, now.rejected_last);
            now = Stepper {
                t: if last { t_end } else { now.t + h },
                y: y_new,
                h: h * factor,
                previous_err: err.max(1e-4),
                rejected_last: false,
            };
            k1 = k7;
            fresh = true;
        }
        Ok(SegmentEnd {
            time_s: now.t,
            state: now.y,
            last_step,
        })
    }

    /// The RMS error norm of a step of size `h` from `y` to `y_new` with stages `k` (the weighted components
    /// against the tolerances' scale): at most 1 for an accepted step.
    #[inline]
    fn error_norm<const N: usize>(
        &self,
        error_weight: &[bool; N],
        h: f64,
        y: &[f64; N],
        y_new: &[f64; N],
        [k1, k3, k4, k5, k6, k7]: [&[f64; N]; 6],
    ) -> f64 {
        let tol = self.tolerances;
        let scale = |a: f64, b: f64| tol.absolute + tol.relative * a.abs().max(b.abs());
        // Statically dispatched (the error norm of every step).
        weighted_rms(error_weight, |i| {
            let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            e / scale(y[i], y_new[i])
        })
    }
}

impl<const N: usize> Stepper<N> {
    /// After a rejected attempt of size `h` with error norm `err` (not finite: the step blew up): the smaller
    /// step to try next from the same start, or an error where the step underflows.
    fn reject(&mut self, h: f64, err: f64, finite: bool) -> Result<(), IntegrationError> {
        self.rejected_last = true;
        self.h = h * if finite { (0.9 * err.powf(-0.2)).max(0.2) } else { 0.25 };
        if self.h < 1e-12 * (1.0 + self.t.abs()) {
            return Err(diverged(self.t, &self.y, "step size underflow"));
        }
        Ok(())
    }
}

/// A segment that diverged at (t, y), and why.
fn diverged<const N: usize>(t: f64, y: &[f64; N], reason: &str) -> IntegrationError {
    IntegrationError::Diverged {
        time_s: t,
        state: y.to_vec(),
        reason: reason.to_string(),
    }
}

/// The initial step size (s) of a segment `span` long from `y` with derivative `k1` (Hairer's heuristic,
/// simplified).
fn initial_step_s<const N: usize>(
    tol: &Tolerances,
    error_weight: &[bool; N],
    y: &[f64; N],
    k1: &[f64; N],
    span: f64,
) -> f64 {
    let scale = |a: f64, b: f64| tol.absolute + tol.relative * a.abs().max(b.abs());
    let weighted = |values: &dyn Fn(usize) -> f64| weighted_rms(error_weight, values);
    let d0 = weighted(&|i| y[i] / scale(y[i], y[i]));
    let d1 = weighted(&|i| k1[i] / scale(y[i], y[i]));
    let h = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    h.min(span.max(1e-12)).max(1e-10)
}

/// One Dormand–Prince step of size `h` from (`t`, `y`) with k1 = f(t, y): the fifth-order solution at t + h and
/// the stages k3 … k7 that the error estimate and the dense output weigh (k2 has no weight in either; k7 =
/// f(t + h, y_new) is the next step's k1).
#[inline]
fn stages<const N: usize>(
    f: &impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
    k1: &[f64; N],
) -> ([f64; N], [[f64; N]; 5]) {
    let k2 = f(t + C2 * h, &stage(y, h, &[(A21, k1)]));
    let k3 = f(t + C3 * h, &stage(y, h, &[(A31, k1), (A32, &k2)]));
    let k4 = f(t + C4 * h, &stage(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]));
    let k5 = f(
        t + C5 * h,
        &stage(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
    );
    let k6 = f(
        t + h,
        &stage(y, h, &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]),
    );
    let y_new = stage(y, h, &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)]);
    let k7 = f(t + h, &y_new);
    (y_new, [k3, k4, k5, k6, k7])
}

/// The next step's size factor: Hairer's PI step control (DOPRI5: exponents 0.2 − 0.75β and β = 0.04), no growth
/// right after a rejection; it cuts rejected steps on the lightly damped roll mode of the 6-DOF model.
fn step_factor(err: f64, previous_err: f64, rejected_last: bool) -> f64 {
    let max_growth = if rejected_last { 1.0 } else { 10.0 };
    if err == 0.0 {
        max_growth
    } else {
        (0.9 * err.powf(-0.17) * previous_err.powf(0.04)).clamp(0.2, max_growth)
    }
}

/// The RMS over the components whose weight is true.
fn weighted_rms<const N: usize>(error_weight: &[bool; N], values: impl Fn(usize) -> f64) -> f64 {
    rms((0..N).filter(|&i| error_weight[i]).map(values))
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    (sum / n.max(1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẏ = [y₁, −y₀]: the harmonic oscillator, y = [sin t, cos t].
    fn oscillator(_t: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[1], -y[0]]
    }

    /// Integrates from t0 to t_end, calling `sample` at t0, t0 + Δ, … and t_end on the dense output.
    fn sampled<const N: usize>(
        integrator: &DormandPrince,
        f: impl Fn(f64, &[f64; N]) -> [f64; N],
        y0: [f64; N],
        t_end: f64,
        interval: f64,
        mut sample: impl FnMut(f64, &[f64; N]),
    ) -> Result<([f64; N], Stats), IntegrationError> {
        let mut stats = Stats::default();
        sample(0.0, &y0);
        let mut next = 1usize;
        let end = integrator.integrate_segment(f, 0.0, y0, None, t_end, &[true; N], &mut stats, |step| {
            while (next as f64 * interval).min(t_end) <= step.end_s() + 1e-12
                && next as f64 * interval < t_end + interval - 1e-9
            {
                let t = (next as f64 * interval).min(t_end);
                sample(t, &step.state_at(t));
                next += 1;
            }
            StepVerdict::Continue
        })?;
        Ok((end.state, stats))
    }

    #[test]
    fn adaptive_integrator_meets_its_tolerance_on_a_known_solution() {
        for tol in [1e-4, 1e-6, 1e-8] {
            let integrator = DormandPrince {
                tolerances: Tolerances {
                    absolute: tol,
                    relative: tol,
                },
                ..Default::default()
            };
            let mut worst: f64 = 0.0;
            let (end, stats) = sampled(&integrator, oscillator, [0.0, 1.0], 20.0, 0.1, |t, y| {
                worst = worst.max((y[0] - t.sin()).abs()).max((y[1] - t.cos()).abs());
            })
            .unwrap();
            // Global error over ~3 periods stays within a small multiple of the local tolerance.
            assert!(worst < 50.0 * tol, "tol {tol}: worst sampled error {worst}");
            assert!((end[0] - 20f64.sin()).abs() < 50.0 * tol);
            assert!(stats.rejected_steps < stats.accepted_steps);
        }
    }

    #[test]
    fn a_segment_resumed_from_its_last_step_equals_one_call_to_the_farther_end() {
        let oscillator = |_: f64, y: &[f64; 2]| [y[1], -y[0]];
        let integrator = DormandPrince::default();
        let run = |t_end: f64, resume: Option<Stepper<2>>, steps: &mut Vec<(f64, [f64; 2])>| {
            let mut stats = Stats::default();
            integrator
                .integrate_segment(
                    oscillator,
                    0.0,
                    [0.0, 1.0],
                    resume,
                    t_end,
                    &[true; 2],
                    &mut stats,
                    |s| {
                        steps.push((s.end_s(), s.end));
                        StepVerdict::Continue
                    },
                )
                .unwrap()
        };
        let (mut whole, mut first, mut rest) = (Vec::new(), Vec::new(), Vec::new());
        let one_go = run(20.0, None, &mut whole);
        let short = run(7.3, None, &mut first);
        let last = short.last_step.expect("the last step was cut short to land on 7.3");
        let resumed = run(20.0, Some(last), &mut rest);
        assert_eq!(resumed.state, one_go.state);
        // The steps before the cut-short one, then the resumed ones, are the one call's.
        let kept = first.iter().filter(|(t, _)| *t <= last.t).count();
        let mut joined = first[..kept].to_vec();
        joined.extend(rest);
        assert_eq!(joined, whole);
    }

    #[test]
    fn dense_output_samples_every_interval_including_both_ends() {
        let mut times = Vec::new();
        sampled(
            &DormandPrince::default(),
            |_, y: &[f64; 1]| [-y[0]],
            [1.0],
            1.0,
            0.25,
            |t, y| {
                times.push(t);
                assert!((y[0] - (-t).exp()).abs() < 1e-6, "exp at {t}: {}", y[0]);
            },
        )
        .unwrap();
        assert_eq!(times, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    }

    #[test]
    fn a_segment_stops_where_the_caller_locates_an_event() {
        // ẏ = 1: stop at the step containing t = 0.3, at exactly 0.3.
        let mut stats = Stats::default();
        let end = DormandPrince::default()
            .integrate_segment(
                |_, _: &[f64; 1]| [1.0],
                0.0,
                [0.0],
                None,
                1.0,
                &[true],
                &mut stats,
                |step| {
                    if step.end_s() >= 0.3 {
                        StepVerdict::StopAt(0.3)
                    } else {
                        StepVerdict::Continue
                    }
                },
            )
            .unwrap();
        assert!(end.time_s == 0.3 && (end.state[0] - 0.3).abs() < 1e-12);
    }

    #[test]
    fn blow_up_is_reported_with_time_and_state() {
        // ẏ = y², y(0) = 1 blows up at t = 1.
        let err = sampled(
            &DormandPrince::default(),
            |_, y: &[f64; 1]| [y[0] * y[0]],
            [1.0],
            2.0,
            0.1,
            |_, _| {},
        )
        .unwrap_err();
        let IntegrationError::Diverged { time_s, state, .. } = err;
        assert!(time_s > 0.9 && time_s < 1.0, "{time_s}");
        assert!(state[0] > 10.0);
    }
}
