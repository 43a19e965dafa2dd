//! The continuous solution of a run: the integrator's dense output, one polynomial piece per accepted step, so that
//! metrics (crossings, extremes, means) are computed on the solution itself, independently of the output sample rate.

use crate::model::integrate::DenseStep;
use crate::model::motion::State;

/// One accepted step's 4th-order interpolant over [start_s, end_s], in the 12-state layout.
#[derive(Debug, Clone, Copy, PartialEq)]
#[doc(hidden)]
pub struct Piece {
    start_s: f64,
    size_s: f64,
    end_s: f64,
    start: [f64; 12],
    coefficients: [[f64; 12]; 4],
}

/// Where the horizontal states [x, y, ψ, u, v, r] sit in the 12-state layout.
const HORIZONTAL_IN_12: [usize; 6] = [0, 1, 5, 6, 7, 11];

/// What the scans of a trajectory evaluate: a function of the whole state, or of one component alone
/// ([`Component`], which evaluates only that component's polynomial: the same number, at a twelfth of the work).
pub trait Probe {
    /// The value at time t inside the piece.
    #[doc(hidden)]
    fn probe(&self, piece: &Piece, t: f64) -> f64;
    /// The value at a state.
    #[doc(hidden)]
    fn of_state(&self, state: &State) -> f64;
}

impl<G: Fn(&State) -> f64> Probe for G {
    fn probe(&self, piece: &Piece, t: f64) -> f64 {
        self(&Trajectory::eval(piece, t))
    }
    fn of_state(&self, state: &State) -> f64 {
        self(state)
    }
}

/// A function of one component of the 12-state layout [x, y, z, φ, θ, ψ, u, v, w, p, q, r].
pub struct Component<G>(pub usize, pub G);

impl<G: Fn(f64) -> f64> Probe for Component<G> {
    fn probe(&self, piece: &Piece, t: f64) -> f64 {
        (self.1)(Trajectory::eval_component(piece, t, self.0))
    }
    fn of_state(&self, state: &State) -> f64 {
        (self.1)(state.to_array6()[self.0])
    }
}

/// The whole run's continuous solution (vehicle states only).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    pieces: Vec<Piece>,
}

impl Trajectory {
    /// The memory one piece of the solution holds (bytes): an accepted step's interpolant.
    pub const PIECE_BYTES: usize = std::mem::size_of::<Piece>();

    /// How many pieces (accepted steps) the solution has.
    pub fn len(&self) -> usize {
        self.pieces.len()
    }

    /// When piece `index` (an accepted step) starts (s).
    pub fn piece_start_s(&self, index: usize) -> f64 {
        self.pieces[index].start_s
    }

    /// Keeps the first `len` pieces (a resumed run goes back to a checkpoint).
    pub fn truncate(&mut self, len: usize) {
        self.pieces.truncate(len);
    }

    /// Appends the pieces of `other` from index `from` on (a resumed run's new pieces).
    pub fn extend_from(&mut self, other: &Trajectory, from: usize) {
        self.pieces.extend_from_slice(&other.pieces[from..]);
    }

    /// Whether the solution has no piece yet.
    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    /// Appends a step of the integrator, whose first `vehicle_states` components are the vehicle's (6 for the
    /// 3-DOF layout, 12 for 6-DOF), valid up to `end_s` (the step's end, or an event inside it).
    pub fn push<const N: usize>(&mut self, step: &DenseStep<N>, vehicle_states: usize, end_s: f64) {
        let mut piece = Piece {
            start_s: step.start_s,
            size_s: step.size_s,
            end_s,
            start: [0.0; 12],
            coefficients: [[0.0; 12]; 4],
        };
        if vehicle_states == 12 {
            // The 6-DOF layout is the pieces' own: copied whole.
            piece.start.copy_from_slice(&step.start[..12]);
            for k in 0..4 {
                piece.coefficients[k].copy_from_slice(&step.coefficients[k][..12]);
            }
            if self.pieces.capacity() == 0 {
                self.pieces.reserve(1024);
            }
            self.pieces.push(piece);
            return;
        }
        for (i, &j) in HORIZONTAL_IN_12.iter().enumerate() {
            piece.start[j] = step.start[i];
            for k in 0..4 {
                piece.coefficients[k][j] = step.coefficients[k][i];
            }
        }
        self.pieces.push(piece);
    }

    /// First time covered (s).
    pub fn start_s(&self) -> f64 {
        self.pieces.first().map_or(0.0, |p| p.start_s)
    }

    /// Last time covered (s).
    pub fn end_s(&self) -> f64 {
        self.pieces.last().map_or(0.0, |p| p.end_s)
    }

    /// The solution up to `t_s` only (what was known at that instant).
    pub fn until(&self, t_s: f64) -> Self {
        let pieces = self
            .pieces
            .iter()
            .take_while(|p| p.start_s < t_s || p.start_s == self.start_s())
            .map(|p| Piece {
                end_s: p.end_s.min(t_s),
                ..*p
            })
            .collect();
        Self { pieces }
    }

    fn piece_index(&self, t: f64) -> usize {
        self.pieces
            .partition_point(|p| p.end_s < t)
            .min(self.pieces.len().saturating_sub(1))
    }

    /// One component of the interpolant (the same arithmetic as [`Self::eval`]).
    fn eval_component(piece: &Piece, t: f64, i: usize) -> f64 {
        let theta = ((t - piece.start_s) / piece.size_s).clamp(0.0, 1.0);
        let c = &piece.coefficients;
        let [r2, r3, r4, r5] = [c[0][i], c[1][i], c[2][i], c[3][i]];
        piece.start[i] + theta * (r2 + (1.0 - theta) * (r3 + theta * (r4 + (1.0 - theta) * r5)))
    }

    fn eval(piece: &Piece, t: f64) -> State {
        let theta = ((t - piece.start_s) / piece.size_s).clamp(0.0, 1.0);
        let c = &piece.coefficients;
        let y: [f64; 12] = std::array::from_fn(|i| {
            let [r2, r3, r4, r5] = [c[0][i], c[1][i], c[2][i], c[3][i]];
            piece.start[i] + theta * (r2 + (1.0 - theta) * (r3 + theta * (r4 + (1.0 - theta) * r5)))
        });
        State::from_array6(&y)
    }

    /// The state at time t (clamped to the covered span).
    pub fn state_at(&self, t: f64) -> State {
        if self.pieces.is_empty() {
            return State::straight(0.0);
        }
        Self::eval(&self.pieces[self.piece_index(t)], t)
    }

    /// The pieces overlapping [from_s, to_s], each clipped to it.
    fn spans(&self, from_s: f64, to_s: f64) -> impl Iterator<Item = (&Piece, f64, f64)> {
        let first = self.piece_index(from_s);
        self.pieces[first.min(self.pieces.len())..]
            .iter()
            .take_while(move |p| p.start_s < to_s)
            .filter_map(move |p| {
                let (a, b) = (p.start_s.max(from_s), p.end_s.min(to_s));
                (b > a).then_some((p, a, b))
            })
    }

    /// Every time in [from_s, to_s] at which g(state) changes sign, located by the Illinois method to ~1e-12 s.
    fn crossings_probe(&self, from_s: f64, to_s: f64, g: impl Probe) -> Vec<f64> {
        let mut out = Vec::new();
        self.scan_crossings(from_s, to_s, &g, &mut |t| {
            out.push(t);
            true
        });
        out
    }

    /// The first sign change of g in [from_s, to_s].
    fn first_crossing_probe(&self, from_s: f64, to_s: f64, g: impl Probe) -> Option<f64> {
        let mut first = None;
        self.scan_crossings(from_s, to_s, &g, &mut |t| {
            first = Some(t);
            false
        });
        first
    }

    /// Hands every sign change of g to `found` (which returns whether to go on); g is evaluated once per piece end.
    fn scan_crossings(&self, from_s: f64, to_s: f64, g: &impl Probe, found: &mut dyn FnMut(f64) -> bool) {
        let mut previous: Option<(f64, f64)> = None;
        for (piece, a, b) in self.spans(from_s, to_s) {
            let ga = match previous {
                Some((t, v)) if t == a => v,
                _ => g.probe(piece, a),
            };
            let gb = g.probe(piece, b);
            previous = Some((b, gb));
            let root = if ga == 0.0 {
                Some(a)
            } else if ga * gb < 0.0 {
                Some(illinois(|t| g.probe(piece, t), a, b, ga, gb))
            } else {
                None
            };
            if let Some(t) = root {
                if !found(t) {
                    return;
                }
            }
        }
    }

    /// The time mean of g over [from_s, to_s] (3-point Gauss–Legendre on each piece: exact for the interpolant's
    /// degree in a linear g).
    fn mean_probe(&self, from_s: f64, to_s: f64, g: impl Probe) -> f64 {
        const NODES: [(f64, f64); 3] = [
            (-0.774_596_669_241_483_4, 5.0 / 9.0),
            (0.0, 8.0 / 9.0),
            (0.774_596_669_241_483_4, 5.0 / 9.0),
        ];
        let (mut sum, mut span) = (0.0, 0.0);
        for (piece, a, b) in self.spans(from_s, to_s) {
            let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
            sum += NODES
                .iter()
                .map(|&(x, w)| w * g.probe(piece, mid + half * x))
                .sum::<f64>()
                * half;
            span += b - a;
        }
        if span > 0.0 {
            sum / span
        } else {
            g.of_state(&self.state_at(from_s))
        }
    }

    /// The largest value of g over [from_s, to_s] and its time: g at every piece's ends (the integrator's steps),
    /// the best of those refined by golden-section search over the pieces on either side of it.
    fn max_probe(&self, from_s: f64, to_s: f64, g: impl Probe) -> Option<(f64, f64)> {
        let spans: Vec<(&Piece, f64, f64)> = self.spans(from_s, to_s).collect();
        let mut best: Option<(f64, f64, usize)> = None;
        for (i, &(piece, a, b)) in spans.iter().enumerate() {
            let candidates: &[f64] = if i == 0 { &[0.0, 1.0] } else { &[1.0] };
            for &f in candidates {
                let t = a + f * (b - a);
                let v = g.probe(piece, t);
                if best.is_none_or(|(_, bv, _)| v > bv) {
                    best = Some((t, v, i));
                }
            }
        }
        let (mut bt, mut bv, i) = best?;
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        for &(piece, a, b) in &spans[i.saturating_sub(1)..(i + 2).min(spans.len())] {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..50 {
                let (m1, m2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
                if g.probe(piece, m1) < g.probe(piece, m2) {
                    lo = m1;
                } else {
                    hi = m2;
                }
            }
            let t = 0.5 * (lo + hi);
            let v = g.probe(piece, t);
            if v > bv {
                (bt, bv) = (t, v);
            }
        }
        Some((bt, bv))
    }

    /// Every time in [from_s, to_s] at which g(state) changes sign, located by the Illinois method to ~1e-12 s.
    pub fn crossings(&self, from_s: f64, to_s: f64, g: impl Fn(&State) -> f64) -> Vec<f64> {
        self.crossings_probe(from_s, to_s, g)
    }

    /// The first sign change of g in [from_s, to_s].
    pub fn first_crossing(&self, from_s: f64, to_s: f64, g: impl Fn(&State) -> f64) -> Option<f64> {
        self.first_crossing_probe(from_s, to_s, g)
    }

    /// The time mean of g over [from_s, to_s] (see [`Self::component_mean`]).
    pub fn mean(&self, from_s: f64, to_s: f64, g: impl Fn(&State) -> f64) -> f64 {
        self.mean_probe(from_s, to_s, g)
    }

    /// The largest value of g over [from_s, to_s] and its time (see [`Self::component_max`]).
    pub fn max(&self, from_s: f64, to_s: f64, g: impl Fn(&State) -> f64) -> Option<(f64, f64)> {
        self.max_probe(from_s, to_s, g)
    }

    /// [`Self::crossings`] of a function of one component.
    pub fn component_crossings(&self, from_s: f64, to_s: f64, g: Component<impl Fn(f64) -> f64>) -> Vec<f64> {
        self.crossings_probe(from_s, to_s, g)
    }

    /// [`Self::first_crossing`] of a function of one component.
    pub fn component_first_crossing(&self, from_s: f64, to_s: f64, g: Component<impl Fn(f64) -> f64>) -> Option<f64> {
        self.first_crossing_probe(from_s, to_s, g)
    }

    /// The time mean of a function of one component over [from_s, to_s] (3-point Gauss–Legendre on each piece).
    pub fn component_mean(&self, from_s: f64, to_s: f64, g: Component<impl Fn(f64) -> f64>) -> f64 {
        self.mean_probe(from_s, to_s, g)
    }

    /// The largest value of a function of one component over [from_s, to_s] and its time.
    pub fn component_max(&self, from_s: f64, to_s: f64, g: Component<impl Fn(f64) -> f64>) -> Option<(f64, f64)> {
        self.max_probe(from_s, to_s, g)
    }

    /// ∫ g(t, state) dt over [from_s, to_s] (3-point Gauss–Legendre on each piece), for an integrand that also
    /// depends on time (a control held between output samples).
    pub fn integral(&self, from_s: f64, to_s: f64, g: impl Fn(f64, &State) -> f64) -> f64 {
        const NODES: [(f64, f64); 3] = [
            (-0.774_596_669_241_483_4, 5.0 / 9.0),
            (0.0, 8.0 / 9.0),
            (0.774_596_669_241_483_4, 5.0 / 9.0),
        ];
        self.spans(from_s, to_s)
            .map(|(piece, a, b)| {
                let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
                NODES
                    .iter()
                    .map(|&(x, w)| {
                        let t = mid + half * x;
                        w * g(t, &Self::eval(piece, t))
                    })
                    .sum::<f64>()
                    * half
            })
            .sum()
    }

    /// The horizontal distance travelled over [from_s, to_s] (m): the length of the dense output's path, each
    /// piece (an accepted step) as 16 chords.
    pub fn path_length_m(&self, from_s: f64, to_s: f64) -> f64 {
        const CHORDS: usize = 16;
        self.spans(from_s, to_s)
            .map(|(piece, a, b)| {
                let at = |k: usize| {
                    let t = a + (b - a) * k as f64 / CHORDS as f64;
                    (Self::eval_component(piece, t, 0), Self::eval_component(piece, t, 1))
                };
                (1..=CHORDS)
                    .map(|k| {
                        let ((x0, y0), (x1, y1)) = (at(k - 1), at(k));
                        (x1 - x0).hypot(y1 - y0)
                    })
                    .sum::<f64>()
            })
            .sum()
    }

    /// The horizontal position (x, y) on the regular grid of [`Self::grid`] (the same numbers), walking the pieces
    /// in order and evaluating only those two components.
    pub fn positions_on_grid(&self, from_s: f64, to_s: f64, interval_s: f64) -> Vec<(f64, f64)> {
        if self.pieces.is_empty() {
            return self
                .grid(from_s, to_s, interval_s)
                .iter()
                .map(|s| (s.position_m.x, s.position_m.y))
                .collect();
        }
        let count = ((to_s - from_s) / interval_s).floor().max(0.0) as usize;
        let last = self.pieces.len() - 1;
        let at = |index: usize, t: f64| {
            let piece = &self.pieces[index];
            (Self::eval_component(piece, t, 0), Self::eval_component(piece, t, 1))
        };
        let mut out = Vec::with_capacity(count + 2);
        let mut index = 0;
        let mut previous = f64::NEG_INFINITY;
        for i in 0..=count {
            let t = from_s + i as f64 * interval_s;
            if t < previous {
                index = 0;
            }
            previous = t;
            // piece_index(t) for increasing t: the first piece whose end is not before t.
            while index < self.pieces.len() && self.pieces[index].end_s < t {
                index += 1;
            }
            out.push(at(index.min(last), t));
        }
        out.push(at(self.piece_index(to_s), to_s));
        out
    }

    /// States on a regular grid from from_s to to_s (both included).
    pub fn grid(&self, from_s: f64, to_s: f64, interval_s: f64) -> Vec<State> {
        let count = ((to_s - from_s) / interval_s).floor().max(0.0) as usize;
        (0..=count)
            .map(|i| self.state_at(from_s + i as f64 * interval_s))
            .chain(std::iter::once(self.state_at(to_s)))
            .collect()
    }
}

/// The Illinois variant of regula falsi: a root of g in [a, b] with g(a)·g(b) < 0, to ~1e-12 s.
pub fn illinois(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut ga: f64, mut gb: f64) -> f64 {
    for _ in 0..200 {
        if (b - a).abs() <= 1e-12 * (1.0 + a.abs()) {
            break;
        }
        let c = b - gb * (b - a) / (gb - ga);
        let gc = g(c);
        if gc == 0.0 {
            return c;
        }
        if gc * gb < 0.0 {
            a = b;
            ga = gb;
        } else {
            ga *= 0.5;
        }
        b = c;
        gb = gc;
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illinois_finds_a_root_to_machine_precision() {
        let root = illinois(|t| t * t - 2.0, 1.0, 2.0, -1.0, 2.0);
        assert!((root - 2f64.sqrt()).abs() < 1e-11, "{root}");
    }
}
