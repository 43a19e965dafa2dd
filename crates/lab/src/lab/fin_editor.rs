//! The fin editor on the hull's side view (issue 31, `docs/fins.md`): the dorsal fin's trapezoid by its four
//! corners, and what dragging one of its handles does to the fin's numbers. Every drag moves what is dragged and
//! nothing else: the fin along the hull, its tip edge (span up and down, sweep fore and aft), one corner (a root
//! corner: the root chord, the station following the root's centre; a tip corner: the tip chord). The area, taper
//! and quarter-chord sweep follow from the corners (`Planform`'s own relations), within the lab's bounds.

use dorsal_core::model::Planform;

/// The fin's numbers the editor changes (the lab's fin sliders).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinShape {
    /// Station x, the centre of the root chord (m, forward of the CG).
    pub x_m: f64,
    /// Area S (m²).
    pub area_m2: f64,
    /// Span b (m).
    pub span_m: f64,
    /// Taper λ = c_t/c_r.
    pub taper: f64,
    /// Quarter-chord sweep Λ (deg, the tip aft when positive).
    pub sweep_deg: f64,
}

/// A handle of the editor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handle {
    /// The fin as a whole: its station x.
    Body,
    /// The tip chord's middle: span (up, down) and sweep (fore, aft).
    Tip,
    /// The root chord's trailing corner.
    RootTrailing,
    /// The root chord's leading corner.
    RootLeading,
    /// The tip chord's trailing corner.
    TipTrailing,
    /// The tip chord's leading corner.
    TipLeading,
}

impl Handle {
    /// Every handle; the corners first (they win where handles overlap, on a short tip).
    pub const ALL: [Handle; 6] = [
        Handle::RootTrailing,
        Handle::RootLeading,
        Handle::TipTrailing,
        Handle::TipLeading,
        Handle::Tip,
        Handle::Body,
    ];
}

/// The lab's bounds of the fin's numbers (its sliders'): x (m), area (m²), span (m), taper, sweep (deg).
pub const X_BOUNDS_M: (f64, f64) = (-0.5, 0.5);
/// Area bounds (m²).
pub const AREA_BOUNDS_M2: (f64, f64) = (0.001, 0.03);
/// Span bounds (m).
pub const SPAN_BOUNDS_M: (f64, f64) = (0.03, 0.19);
/// Sweep bounds (deg): forward sweep to −30°, aft to 60°.
pub const SWEEP_BOUNDS_DEG: (f64, f64) = (-30.0, 60.0);

/// The fin by its corners: the body x of the root's trailing and leading corners and the tip's (m) and the span
/// (m), the tip a straight edge at height b above the root.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Corners {
    root: [f64; 2],
    tip: [f64; 2],
    span_m: f64,
}

impl FinShape {
    /// The fin's planform.
    pub fn planform(&self) -> Planform {
        Planform::from_area(self.area_m2, self.span_m, self.taper, self.sweep_deg)
    }

    /// The outline as (body x, height above the root) (m): root trailing, root leading, tip leading, tip trailing
    /// (a closed polygon's order).
    pub fn outline(&self) -> [(f64, f64); 4] {
        let c = self.planform().corners_x_m(self.x_m);
        let b = self.span_m;
        [(c[0], 0.0), (c[1], 0.0), (c[3], b), (c[2], b)]
    }

    /// Where a handle is, as (body x, height above the root) (m); the body's handle is the root chord's centre.
    pub fn handle_at(&self, handle: Handle) -> (f64, f64) {
        let [rt, rl, tl, tt] = self.outline();
        match handle {
            Handle::Body => (self.x_m, 0.5 * self.span_m),
            Handle::Tip => (0.5 * (tl.0 + tt.0), self.span_m),
            Handle::RootTrailing => rt,
            Handle::RootLeading => rl,
            Handle::TipTrailing => tt,
            Handle::TipLeading => tl,
        }
    }

    /// The shape after dragging `handle` by `dx_m` forward and `dh_m` up: each direction moved as far as the
    /// bounds let it (so a drag into a bound slides along it), a degenerate fin never made.
    pub fn dragged(&self, handle: Handle, dx_m: f64, dh_m: f64) -> FinShape {
        let along = self.dragged_by(handle, dx_m, 0.0);
        along.dragged_by(handle, 0.0, dh_m)
    }

    /// One direction of a drag: the whole move where it stays within the bounds, else the largest fraction of it
    /// that does (bisection; the shape's numbers are monotone in the move).
    fn dragged_by(&self, handle: Handle, dx_m: f64, dh_m: f64) -> FinShape {
        let at = |t: f64| self.corners().moved(handle, t * dx_m, t * dh_m).shape();
        if let Some(shape) = at(1.0) {
            return shape;
        }
        let (mut good, mut bad) = (0.0, 1.0);
        for _ in 0..40 {
            let mid = 0.5 * (good + bad);
            if at(mid).is_some() {
                good = mid;
            } else {
                bad = mid;
            }
        }
        at(good).unwrap_or(*self)
    }

    fn corners(&self) -> Corners {
        let [rt, rl, tl, tt] = self.outline();
        Corners {
            root: [rt.0, rl.0],
            tip: [tt.0, tl.0],
            span_m: self.span_m,
        }
    }
}

impl Corners {
    fn moved(mut self, handle: Handle, dx: f64, dh: f64) -> Corners {
        match handle {
            Handle::Body => {
                self.root.iter_mut().chain(self.tip.iter_mut()).for_each(|x| *x += dx);
            }
            Handle::Tip => {
                self.tip.iter_mut().for_each(|x| *x += dx);
                self.span_m += dh;
            }
            Handle::RootTrailing => self.root[0] += dx,
            Handle::RootLeading => self.root[1] += dx,
            Handle::TipTrailing => self.tip[0] += dx,
            Handle::TipLeading => self.tip[1] += dx,
        }
        self
    }

    /// The shape these corners make, where it is within the bounds: c_r = root span of x, c_t likewise,
    /// λ = c_t/c_r, S = b·(c_r + c_t)/2, tan Λ = (x_c/4,root − x_c/4,tip)/b with each quarter-chord point a quarter
    /// chord aft of its leading corner.
    fn shape(&self) -> Option<FinShape> {
        let b = self.span_m;
        let root_chord = self.root[1] - self.root[0];
        let tip_chord = self.tip[1] - self.tip[0];
        let within = |v: f64, (lo, hi): (f64, f64)| v.is_finite() && v >= lo && v <= hi;
        if !(within(b, SPAN_BOUNDS_M) && root_chord > 1e-4 && tip_chord >= 0.0 && tip_chord <= root_chord) {
            return None;
        }
        let quarter = |[trailing, leading]: [f64; 2]| leading - 0.25 * (leading - trailing);
        let shape = FinShape {
            x_m: 0.5 * (self.root[0] + self.root[1]),
            area_m2: 0.5 * b * (root_chord + tip_chord),
            span_m: b,
            taper: tip_chord / root_chord,
            sweep_deg: ((quarter(self.root) - quarter(self.tip)) / b).atan().to_degrees(),
        };
        (within(shape.x_m, X_BOUNDS_M)
            && within(shape.area_m2, AREA_BOUNDS_M2)
            && within(shape.sweep_deg, SWEEP_BOUNDS_DEG))
        .then_some(shape)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The thesis's fin, erected at 0.15 m.
    fn thesis_fin() -> FinShape {
        let d = dorsal_core::model::vehicle::Vehicle::default_remus().dorsal_fin;
        FinShape {
            x_m: 0.15,
            area_m2: d.area_m2,
            span_m: d.span_m,
            taper: 1.0,
            sweep_deg: 0.0,
        }
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn the_outline_is_the_planform_and_a_zero_drag_changes_nothing() {
        let fin = thesis_fin();
        let [rt, rl, tl, tt] = fin.outline();
        let chord = fin.area_m2 / fin.span_m;
        assert!(close(rl.0 - rt.0, chord) && close(tl.0 - tt.0, chord) && close(rt.0, tt.0));
        assert!(close(0.5 * (rt.0 + rl.0), 0.15) && close(tl.1, fin.span_m));
        for handle in Handle::ALL {
            let same = fin.dragged(handle, 0.0, 0.0);
            for (a, b) in [
                (same.x_m, fin.x_m),
                (same.area_m2, fin.area_m2),
                (same.span_m, fin.span_m),
                (same.taper, fin.taper),
                (same.sweep_deg, fin.sweep_deg),
            ] {
                assert!(close(a, b), "{handle:?}: {same:?}");
            }
        }
    }

    #[test]
    fn each_handle_moves_what_it_drags_and_nothing_else() {
        let fin = thesis_fin();
        let chord = fin.area_m2 / fin.span_m;
        // The body: x only.
        let moved = fin.dragged(Handle::Body, 0.05, 0.02);
        assert!(close(moved.x_m, 0.20) && close(moved.area_m2, fin.area_m2) && close(moved.sweep_deg, 0.0));
        // The tip up: the span, the area with it, the chords and the sweep kept.
        let taller = fin.dragged(Handle::Tip, 0.0, 0.02);
        assert!(close(taller.span_m, fin.span_m + 0.02) && close(taller.taper, 1.0));
        assert!(close(taller.area_m2, chord * (fin.span_m + 0.02)) && close(taller.sweep_deg, 0.0));
        // The tip aft by its own height: 45° of sweep, the root where it was.
        let swept = fin.dragged(Handle::Tip, -fin.span_m, 0.0);
        assert!(close(swept.sweep_deg, 45.0) && close(swept.x_m, fin.x_m) && close(swept.area_m2, fin.area_m2));
        // The root's leading corner forward: the root chord longer, the station at the root's new centre, the tip
        // chord kept (so the taper falls), the other corners in place.
        let longer = fin.dragged(Handle::RootLeading, 0.02, 0.0);
        let [rt, _, tl, tt] = longer.outline();
        let [rt0, _, tl0, tt0] = fin.outline();
        assert!(close(rt.0, rt0.0) && close(tl.0, tl0.0) && close(tt.0, tt0.0));
        assert!(close(longer.taper, chord / (chord + 0.02)) && close(longer.x_m, fin.x_m + 0.01));
        // The tip's leading corner aft: the tip chord shorter (taper), the root untouched.
        let tapered = fin.dragged(Handle::TipLeading, -0.5 * chord, 0.0);
        assert!(close(tapered.taper, 0.5) && close(tapered.x_m, fin.x_m));
        assert!(close(tapered.area_m2, 0.75 * fin.area_m2));
    }

    #[test]
    fn a_drag_past_a_bound_stops_at_it() {
        let fin = thesis_fin();
        // The tip's corner cannot pass the root's chord: the taper stops at 1.
        let wider = fin.dragged(Handle::TipLeading, 0.05, 0.0);
        assert!(wider.taper <= 1.0 && close(wider.taper, 1.0), "{wider:?}");
        // The fin stops at the lab's x bound, sliding along it as the drag goes on upward.
        let far = fin.dragged(Handle::Body, 2.0, 0.0);
        assert!((far.x_m - X_BOUNDS_M.1).abs() < 1e-6, "{far:?}");
        let tallest = fin.dragged(Handle::Tip, 0.0, 1.0);
        assert!(tallest.span_m <= SPAN_BOUNDS_M.1 && tallest.area_m2 <= AREA_BOUNDS_M2.1 + 1e-12);
        assert!(tallest.span_m > fin.span_m + 0.05, "{tallest:?}");
        // A root corner dragged through the other never makes a degenerate fin.
        let crushed = fin.dragged(Handle::RootLeading, -1.0, 0.0);
        assert!(
            crushed.taper <= 1.0 && crushed.area_m2 >= AREA_BOUNDS_M2.0,
            "{crushed:?}"
        );
    }

    #[test]
    fn the_core_planform_reads_the_dragged_shape_back() {
        // The shape a drag makes is the planform the vehicle gets: its corners are where the drag put them.
        let fin = thesis_fin()
            .dragged(Handle::TipTrailing, 0.01, 0.0)
            .dragged(Handle::Tip, -0.03, 0.01);
        let c = fin.planform().corners_x_m(fin.x_m);
        let [rt, rl, tl, tt] = fin.outline();
        assert!(close(c[0], rt.0) && close(c[1], rl.0) && close(c[3], tl.0) && close(c[2], tt.0));
        assert!(fin.sweep_deg > 0.0 && fin.taper < 1.0, "{fin:?}");
    }
}
