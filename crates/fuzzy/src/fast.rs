//! The hot path of exact defuzzification: Mamdani outputs of piecewise-linear terms, implied
//! by `Minimum` or `AlgebraicProduct`, aggregated by `Maximum`, defuzzified by centroid or
//! bisector. Same mathematics as the general sweep in `defuzz.rs` (cut at every vertex and
//! clipping point, upper envelope of straight pieces per cut, closed-form area and moment), but
//! monomorphised end to end with the accumulation inlined.
//!
//! Two forms: [`Tables`], built with the system, cut each output universe at every term vertex
//! once, so an evaluation only splits the cuts where a term meets its level (no sorting); the
//! event sweep [`try_exact`] sorts the implied vertices per evaluation and serves what the
//! tables do not (hedged consequents, more vertices than they hold).

use crate::Real;
use crate::defuzz::{
    Aggregate, Defuzzifier, Implied, line_area, line_moment_x6, split_line_at_area,
};
use crate::membership::{MembershipFunction, Polyline, falling, rising, trapezoid, triangle};
use crate::operators::{Hedge, SNorm, TNorm};
use crate::rule::Node;

/// The most active implied sets handled here (more go to the general sweep).
const MAX_SETS: usize = 12;

/// The most vertices (all sets together) handled here.
const MAX_EVENTS: usize = 96;

#[derive(Clone, Copy)]
struct Set<T> {
    start: usize,
    len: usize,
    left: T,
    right: T,
}

/// `Some(result)` if this path applies (`result` is `None` for an empty set), `None` otherwise.
#[allow(clippy::option_option)]
pub(crate) fn try_exact<T: Real>(
    agg: &Aggregate<'_, '_, T>,
    method: Defuzzifier,
    verts: &mut [(T, T)],
) -> Option<Option<T>> {
    if agg.aggregation != SNorm::Maximum
        || !matches!(method, Defuzzifier::Centroid | Defuzzifier::Bisector)
    {
        return None;
    }
    let product = match agg.implication {
        TNorm::Minimum => false,
        TNorm::AlgebraicProduct => true,
        _ => return None,
    };
    let mut sets = [Set {
        start: 0,
        len: 0,
        left: T::ZERO,
        right: T::ZERO,
    }; MAX_SETS];
    let mut k = 0usize;
    let mut n = 0usize;
    for f in agg.implied.iter().filter(|f| f.level > T::ZERO) {
        let term = agg.output.terms.get(f.term as usize)?;
        let neg = if f.rule == u32::MAX {
            false
        } else {
            let hedges = agg
                .rules
                .get(f.rule as usize)?
                .consequents
                .get(f.consequent as usize)?
                .hedges;
            if hedges.iter().any(|h| *h != Hedge::Not) {
                return None;
            }
            hedges.len() % 2 == 1
        };
        if matches!(term.membership, MembershipFunction::Singleton { .. }) {
            return None;
        }
        if k == MAX_SETS {
            return None;
        }
        let h = f.level;
        let start = n;
        // Fast lane: a triangle clipped (minimum) or scaled (product), not negated.
        if let (MembershipFunction::Triangle { left, peak, right }, false) = (&term.membership, neg)
        {
            let (l, p, r) = (*left, *peak, *right);
            if n + 5 > verts.len() {
                return None;
            }
            verts[n] = (l, T::ZERO);
            if product || h >= T::ONE {
                verts[n + 1] = (p, h);
                verts[n + 2] = (r, T::ZERO);
                n += 3;
            } else {
                verts[n + 1] = (l + h * (p - l), h);
                verts[n + 2] = (r - h * (r - p), h);
                verts[n + 3] = (r, T::ZERO);
                n += 4;
            }
            sets[k] = Set {
                start,
                len: n - start,
                left: T::ZERO,
                right: T::ZERO,
            };
            k += 1;
            continue;
        }
        let pl: Polyline<'_, T> = term.membership.polyline()?;
        let yv = |y: T| if neg { T::ONE - y } else { y };
        let imp = |y: T| if product { h * y } else { h.min(y) };
        let pts = pl.points();
        for (i, &(x, y)) in pts.iter().enumerate() {
            let y = yv(y);
            *verts.get_mut(n)? = (x, imp(y));
            n += 1;
            if !product && let Some(&(x1, y1)) = pts.get(i + 1) {
                let y1 = yv(y1);
                if x1 > x && ((y < h && y1 > h) || (y > h && y1 < h)) {
                    *verts.get_mut(n)? = (x + (h - y) / (y1 - y) * (x1 - x), h);
                    n += 1;
                }
            }
        }
        sets[k] = Set {
            start,
            len: n - start,
            left: imp(yv(pl.left)),
            right: imp(yv(pl.right)),
        };
        k += 1;
    }
    let sets = &sets[..k];
    let verts = &verts[..n];
    if n > MAX_EVENTS {
        return None;
    }
    // Every vertex is an event; sort them by position (insertion sort: the sets of an output
    // usually come in order, so the list is nearly sorted already).
    let mut events = [0u8; MAX_EVENTS];
    let mut owner = [0u8; MAX_EVENTS];
    for (si, s) in sets.iter().enumerate() {
        for o in &mut owner[s.start..s.start + s.len] {
            *o = si as u8;
        }
    }
    for (i, e) in events.iter_mut().take(n).enumerate() {
        *e = i as u8;
    }
    for i in 1..n {
        let e = events[i];
        let x = verts[e as usize].0;
        let mut j = i;
        while j > 0 && verts[events[j - 1] as usize].0 > x {
            events[j] = events[j - 1];
            j -= 1;
        }
        events[j] = e;
    }
    let events = &events[..n];
    let owner = &owner[..n];
    let (lo, hi) = (agg.output.universe.min, agg.output.universe.max);
    let swept = Swept {
        verts,
        sets,
        events,
        owner,
        lo,
        hi,
    };
    Some(centroid_or_bisector(&swept, method, lo, hi))
}

/// A set given as straight pieces `(x0, y0) - (x1, y1)`, left to right.
trait Pieces<T> {
    /// Visits the pieces until `visit` returns `false`.
    fn each<V: FnMut(T, T, T, T) -> bool>(&self, visit: &mut V);
}

/// The centroid (or, for any other method, the bisector) of `set` over `[lo, hi]`; `None` for
/// an empty set. The bisector walks the pieces a second time, to the one holding half of the
/// area.
#[inline]
fn centroid_or_bisector<T: Real, P: Pieces<T>>(
    set: &P,
    method: Defuzzifier,
    lo: T,
    hi: T,
) -> Option<T> {
    let mut area = T::ZERO;
    let mut moment = T::ZERO;
    set.each(&mut |x0, y0, x1, y1| {
        area += line_area(x0, y0, x1, y1);
        moment += line_moment_x6(x0, y0, x1, y1);
        true
    });
    if area <= T::ZERO {
        return None;
    }
    if method == Defuzzifier::Centroid {
        let c = moment / (T::from_f64(6.0) * area);
        return Some(c.clamp_to(lo, hi));
    }
    let half = area * T::HALF;
    let mut cum = T::ZERO;
    let mut at = hi;
    set.each(&mut |x0, y0, x1, y1| {
        let pa = line_area(x0, y0, x1, y1);
        if pa > T::ZERO && cum + pa >= half {
            at = split_line_at_area(x0, y0, x1, y1, half - cum);
            return false;
        }
        cum += pa;
        true
    });
    Some(at)
}

/// The event sweep's set: sorted vertex events over `[lo, hi]` (see [`sweep`]).
struct Swept<'s, T> {
    verts: &'s [(T, T)],
    sets: &'s [Set<T>],
    events: &'s [u8],
    owner: &'s [u8],
    lo: T,
    hi: T,
}

impl<T: Real> Pieces<T> for Swept<'_, T> {
    #[inline]
    fn each<V: FnMut(T, T, T, T) -> bool>(&self, visit: &mut V) {
        sweep(
            self.verts,
            self.sets,
            self.events,
            self.owner,
            self.lo,
            self.hi,
            visit,
        );
    }
}

/// The precomputed cuts' set of one output (see [`Tables::walk`]).
struct Cuts<'s, T> {
    tables: &'s Tables<T>,
    range: core::ops::Range<usize>,
    slots: &'s [Implied<T>],
    product: bool,
}

impl<T: Real> Pieces<T> for Cuts<'_, T> {
    #[inline]
    fn each<V: FnMut(T, T, T, T) -> bool>(&self, visit: &mut V) {
        self.tables
            .walk(self.range.clone(), self.slots, self.product, visit);
    }
}

/// The straight piece a set is on between two events: `y = y0 + k (x - x0)`.
#[derive(Clone, Copy)]
struct Piece<T> {
    x0: T,
    y0: T,
    k: T,
}

/// Writes the ends `(y(xa), y(xb))` of the piece of every set in the bit mask `alive` to the
/// front of `lines`, in set order; returns how many.
#[inline]
fn alive_lines<T: Real>(
    pieces: &[Piece<T>; MAX_SETS],
    alive: u32,
    xa: T,
    xb: T,
    lines: &mut [(T, T); MAX_SETS],
) -> usize {
    let mut k = 0usize;
    let mut bits = alive;
    while bits != 0 {
        let i = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        let p = pieces[i];
        lines[k] = (p.y0 + p.k * (xa - p.x0), p.y0 + p.k * (xb - p.x0));
        k += 1;
    }
    k
}

/// Visits the straight pieces `(x0, y0) -> (x1, y1)` of the upper envelope over `[lo, hi]`
/// until `visit` returns `false`. `events` are the vertex indices sorted by position, `owner`
/// the set of each vertex.
#[inline]
fn sweep<T: Real, V: FnMut(T, T, T, T) -> bool>(
    verts: &[(T, T)],
    sets: &[Set<T>],
    events: &[u8],
    owner: &[u8],
    lo: T,
    hi: T,
    mut visit: V,
) {
    let flat = |y: T| Piece {
        x0: T::ZERO,
        y0: y,
        k: T::ZERO,
    };
    let mut pieces = [flat(T::ZERO); MAX_SETS];
    let mut alive = 0u32;
    for (i, s) in sets.iter().enumerate() {
        pieces[i] = flat(s.left);
        if s.left > T::ZERO {
            alive |= 1 << i;
        }
    }
    let mut lines = [(T::ZERO, T::ZERO); MAX_SETS];
    let mut xa = lo;
    for &e in events {
        let (x, _) = verts[e as usize];
        if x > xa {
            let xb = x.min(hi);
            if alive != 0 {
                let k = alive_lines(&pieces, alive, xa, xb, &mut lines);
                if !envelope(xa, xb, &lines[..k], &mut visit) {
                    return;
                }
            }
            xa = xb;
            if x >= hi {
                return;
            }
        }
        // The set of this vertex moves on to its next piece.
        let si = owner[e as usize] as usize;
        let s = sets[si];
        let v = e as usize;
        let piece = if v + 1 >= s.start + s.len {
            flat(s.right)
        } else {
            let (x0, y0) = verts[v];
            let (x1, y1) = verts[v + 1];
            let dx = x1 - x0;
            if dx > T::ZERO {
                Piece {
                    x0,
                    y0,
                    k: (y1 - y0) / dx,
                }
            } else {
                flat(y1)
            }
        };
        pieces[si] = piece;
        if piece.y0 > T::ZERO || piece.k != T::ZERO {
            alive |= 1 << si;
        } else {
            alive &= !(1 << si);
        }
    }
    if xa < hi && alive != 0 {
        let k = alive_lines(&pieces, alive, xa, hi, &mut lines);
        envelope(xa, hi, &lines[..k], &mut visit);
    }
}

/// The upper envelope of lines `(value at xa, value at xb)` on one cut.
// Inlined into both call sites of the sweep so the visitor closure inlines too (measured: 9
// calls per evaluation of the obstacle-avoidance system otherwise).
#[allow(clippy::inline_always)]
#[inline(always)]
pub(crate) fn envelope<T: Real, V: FnMut(T, T, T, T) -> bool>(
    xa: T,
    xb: T,
    ls: &[(T, T)],
    visit: &mut V,
) -> bool {
    match *ls {
        [(ya, yb)] => return visit(xa, ya, xb, yb),
        [(a0, a1), (b0, b1)] => {
            // Two lines (the common case: neighbouring terms overlap): at most one crossing.
            let (d0, d1) = (a0 - b0, a1 - b1);
            if d0 >= T::ZERO && d1 >= T::ZERO {
                return visit(xa, a0, xb, a1);
            }
            if d0 <= T::ZERO && d1 <= T::ZERO {
                return visit(xa, b0, xb, b1);
            }
            let s = d0 / (d0 - d1);
            let xm = xa + (xb - xa) * s;
            let ym = a0 + (a1 - a0) * s;
            return if d0 > T::ZERO {
                visit(xa, a0, xm, ym) && visit(xm, ym, xb, b1)
            } else {
                visit(xa, b0, xm, ym) && visit(xm, ym, xb, a1)
            };
        }
        _ => {}
    }
    let lerp = |s: T| xa + (xb - xa) * s;
    let at = |l: (T, T), s: T| l.0 + (l.1 - l.0) * s;
    let mut cur = 0usize;
    for (i, l) in ls.iter().enumerate() {
        let c = ls[cur];
        if l.0 > c.0 || (l.0 == c.0 && l.1 > c.1) {
            cur = i;
        }
    }
    let mut s0 = T::ZERO;
    loop {
        let c = ls[cur];
        let slope_c = c.1 - c.0;
        let mut next: Option<(T, usize)> = None;
        for (i, l) in ls.iter().enumerate() {
            let slope = l.1 - l.0;
            if slope <= slope_c {
                continue;
            }
            // A steeper line meeting `c` at (or, rounded, before) `s0` is on top right after
            // it; of lines meeting at one point the steepest wins.
            let s = ((c.0 - l.0) / (slope - slope_c)).max(s0);
            if s < T::ONE
                && next.is_none_or(|(sn, j)| s < sn || (s == sn && slope > ls[j].1 - ls[j].0))
            {
                next = Some((s, i));
            }
        }
        let s1 = next.map_or(T::ONE, |(s, _)| s);
        if s1 > s0 && !visit(lerp(s0), at(c, s0), lerp(s1), at(c, s1)) {
            return false;
        }
        match next {
            Some((s, i)) => {
                s0 = s;
                cur = i;
            }
            None => return true,
        }
    }
}

// ---- precomputed cuts ---------------------------------------------------------------------

/// The most cuts (stretches between neighbouring term vertices) of all tabled outputs.
const TABLE_CUTS: usize = 32;

/// The most (cut, term) pairs of all tabled outputs.
const TABLE_ENTRIES: usize = 64;

/// The most outputs tabled.
const TABLE_OUTPUTS: usize = 4;

/// The most terms on one cut.
const CUT_TERMS: usize = 6;

/// The most rules tabled.
const TABLE_RULES: usize = 64;

/// The most propositions of all tabled rules.
const TABLE_PROPS: usize = 192;

/// The most consequents of all tabled rules.
const TABLE_CONS: usize = 96;

/// The most inputs whose terms are tabled.
const TABLE_INPUTS: usize = 8;

/// The most input terms tabled.
const TABLE_TERMS: usize = 32;

/// An input term as its degree is computed: the parameters and the widths the ramps divide
/// by, and the open shoulders (`Trapezoid(-inf, -inf, c, d)`, `Trapezoid(a, b, inf, inf)`) as
/// their one ramp; the same bits as [`MembershipFunction::degree`].
#[derive(Clone, Copy, PartialEq)]
enum Ramps<T> {
    /// `Triangle { left, peak, right }`, widths `[peak - left, right - peak]`.
    Triangle([T; 3], [T; 2]),
    /// `Trapezoid { a, b, c, d }`, widths `[b - a, d - c]`.
    Trapezoid([T; 4], [T; 2]),
    /// An open left shoulder: `c`, `d`, `d - c`.
    Falling(T, T, T),
    /// An open right shoulder: `a`, `b`, `b - a`.
    Rising(T, T, T),
}

impl<T: Real> Ramps<T> {
    /// The ramps of a triangle or trapezoid, `None` for any other shape.
    fn of(mf: &MembershipFunction<'_, T>) -> Option<Self> {
        let inf = T::INFINITY;
        Some(match *mf {
            MembershipFunction::Triangle { left, peak, right } => {
                Self::Triangle([left, peak, right], [peak - left, right - peak])
            }
            MembershipFunction::Trapezoid { a, b, c, d }
                if a == -inf && b == -inf && c.is_finite() && d.is_finite() =>
            {
                Self::Falling(c, d, d - c)
            }
            MembershipFunction::Trapezoid { a, b, c, d }
                if c == inf && d == inf && a.is_finite() && b.is_finite() =>
            {
                Self::Rising(a, b, b - a)
            }
            MembershipFunction::Trapezoid { a, b, c, d } => {
                Self::Trapezoid([a, b, c, d], [b - a, d - c])
            }
            _ => return None,
        })
    }

    /// The degree of `x` (finite).
    #[inline]
    fn degree(&self, x: T) -> T {
        match *self {
            Self::Triangle(p, w) => triangle(x, p, w),
            Self::Trapezoid(p, w) => trapezoid(x, p, w),
            Self::Falling(c, d, fall) => falling(x, c, d, fall),
            Self::Rising(a, b, rise) => rising(x, a, b, rise),
        }
    }
}

/// One output universe cut at every vertex of every term, built once with the system.
///
/// On each cut every term is one straight piece; the table keeps, per cut, the pieces of the
/// terms that are not zero there. At evaluation the implied sets (each term clipped or scaled
/// by its level) are then straight pieces too once a cut is split at the clipping points, so
/// the upper envelope needs no sorting and no vertex list.
#[derive(Clone, PartialEq)]
pub(crate) struct Tables<T> {
    /// Per output: the cuts `start..end` (`start == end`: not tabled).
    outputs: [(u8, u8); TABLE_OUTPUTS],
    /// Per cut: its ends.
    cuts: [(T, T); TABLE_CUTS],
    /// Per cut: its entries are `first[c]..first[c + 1]`.
    first: [u8; TABLE_CUTS + 1],
    /// Per entry: the term's values at the cut's ends and its slope.
    lines: [(T, T, T); TABLE_ENTRIES],
    /// Per entry: the term.
    terms: [u8; TABLE_ENTRIES],
    /// Whether the rules are tabled (a conjunctive rule base that fits).
    rules_on: bool,
    /// Number of rules.
    rules: usize,
    /// Whether some tabled proposition is negated.
    negations: bool,
    /// Whether no input term can give the degree `-0` (triangles, trapezoids, rectangles,
    /// ramps, singletons, gaussians: every degree is `+0` or more).
    no_negative_zero: bool,
    /// Per rule: where its propositions and consequents are, and its weight.
    rows: [Row<T>; TABLE_RULES],
    /// Per further proposition: the index of its degree (`input * terms_per_input + term`)
    /// and whether it is negated.
    props: [Prop; TABLE_PROPS],
    /// Per consequent (maximum aggregation only): its implied slot
    /// (`output * implied_per_output + term`).
    cons: [u16; TABLE_CONS],
    /// Per input: its terms `ramps[start..end]` (`start == end`: not tabled, some term is
    /// neither a triangle nor a trapezoid).
    inputs: [(u8, u8); TABLE_INPUTS],
    /// The tabled input terms, in order.
    ramps: [Ramps<T>; TABLE_TERMS],
}

/// A proposition of a tabled rule: the index of its degree, and whether it is negated.
type Prop = (u16, bool);

/// One tabled rule: its first proposition, further ones `props[rest..rest + n_rest]`; its
/// first implied slot `s0` (`u16::MAX`: none), further ones `cons[more..more + n_more]`.
#[derive(Clone, Copy, PartialEq)]
struct Row<T> {
    weight: T,
    first: Prop,
    s0: u16,
    rest: u16,
    n_rest: u16,
    more: u16,
    n_more: u16,
}

/// [`Tables`] on the heap where there is one (they take a few KiB), inline otherwise.
#[cfg(feature = "alloc")]
pub(crate) type Boxed<T> = alloc::boxed::Box<Tables<T>>;

/// [`Tables`] on the heap where there is one (they take a few KiB), inline otherwise.
#[cfg(not(feature = "alloc"))]
pub(crate) type Boxed<T> = Tables<T>;

impl<T> core::fmt::Debug for Tables<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Tables")
            .field("outputs", &self.outputs)
            .finish_non_exhaustive()
    }
}

/// The values at `xa` (from the right) and `xb` (from the left) of the piece of `pl` over the
/// open interval `(xa, xb)`, which holds no vertex; exact at vertices.
fn piece_ends<T: Real>(pl: &Polyline<'_, T>, xa: T, xb: T) -> (T, T) {
    let pts = pl.points();
    match (pts.first(), pts.last()) {
        (Some(&(x0, _)), _) if xb <= x0 => return (pl.left, pl.left),
        (_, Some(&(x1, _))) if xa >= x1 => return (pl.right, pl.right),
        (None, _) | (_, None) => return (pl.left, pl.left),
        _ => {}
    }
    for w in pts.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x0 <= xa && xb <= x1 && x0 < x1 {
            let at = |x: T| {
                if x == x0 {
                    y0
                } else if x == x1 {
                    y1
                } else {
                    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
                }
            };
            return (at(xa), at(xb));
        }
    }
    (T::ZERO, T::ZERO)
}

impl<T: Real> Tables<T> {
    /// [`Tables::new`], boxed where there is a heap.
    pub(crate) fn boxed(
        def: &crate::system::Definition<'_, T>,
        req: &crate::scratch::Requirements,
        per_term: bool,
    ) -> Boxed<T> {
        #[cfg(feature = "alloc")]
        return alloc::boxed::Box::new(Self::new(def, req, per_term));
        #[cfg(not(feature = "alloc"))]
        return Self::new(def, req, per_term);
    }

    /// The tables of a checked definition: its rules (see [`Self::add_rules`]) and every
    /// output they serve (see [`Self::add_cuts`]).
    pub(crate) fn new(
        def: &crate::system::Definition<'_, T>,
        req: &crate::scratch::Requirements,
        per_term: bool,
    ) -> Self {
        let mut t = Self::empty();
        t.rules_on = t.add_rules(def, req, per_term).is_some();
        t.add_inputs(def);
        t.no_negative_zero = def.inputs.iter().flat_map(|v| v.terms.iter()).all(|term| {
            matches!(
                term.membership,
                MembershipFunction::Triangle { .. }
                    | MembershipFunction::Trapezoid { .. }
                    | MembershipFunction::Rectangle { .. }
                    | MembershipFunction::Ramp { .. }
                    | MembershipFunction::Singleton { .. }
                    | MembershipFunction::Gaussian { .. }
            )
        });
        t.add_cuts(def, per_term);
        t
    }

    /// Nothing tabled.
    fn empty() -> Self {
        Self {
            outputs: [(0, 0); TABLE_OUTPUTS],
            cuts: [(T::ZERO, T::ZERO); TABLE_CUTS],
            first: [0; TABLE_CUTS + 1],
            lines: [(T::ZERO, T::ZERO, T::ZERO); TABLE_ENTRIES],
            terms: [0; TABLE_ENTRIES],
            rules_on: false,
            rules: 0,
            negations: false,
            no_negative_zero: false,
            rows: [Row {
                weight: T::ZERO,
                first: (0, false),
                s0: u16::MAX,
                rest: 0,
                n_rest: 0,
                more: 0,
                n_more: 0,
            }; TABLE_RULES],
            props: [(0, false); TABLE_PROPS],
            cons: [0; TABLE_CONS],
            inputs: [(0, 0); TABLE_INPUTS],
            ramps: [Ramps::Falling(T::ZERO, T::ZERO, T::ZERO); TABLE_TERMS],
        }
    }

    /// Tables the terms of every input that has only triangles and trapezoids, while they fit.
    fn add_inputs(&mut self, def: &crate::system::Definition<'_, T>) {
        let mut n = 0usize;
        for (i, var) in def.inputs.iter().enumerate().take(TABLE_INPUTS) {
            let start = n;
            for term in var.terms.iter() {
                if let (Some(r), Some(slot)) = (Ramps::of(&term.membership), self.ramps.get_mut(n))
                {
                    *slot = r;
                    n += 1;
                } else {
                    n = start;
                    break;
                }
            }
            // Both fit in u8: n <= TABLE_TERMS.
            self.inputs[i] = (start as u8, n as u8);
        }
    }

    /// Writes input `i`'s degree in each of its terms at `x` (finite) to `row`; `false` (and
    /// nothing written) if its terms are not tabled.
    #[inline]
    pub(crate) fn fuzzify(&self, i: usize, x: T, row: &mut [T]) -> bool {
        let Some(&(start, end)) = self.inputs.get(i) else {
            return false;
        };
        let Some(ramps) = self.ramps.get(start as usize..end as usize) else {
            return false;
        };
        if ramps.is_empty() || ramps.len() != row.len() {
            return false;
        }
        for (d, r) in row.iter_mut().zip(ramps) {
            *d = r.degree(x);
        }
        true
    }

    /// Tables the rules; `None` if they do not fit or an antecedent is not a conjunction of
    /// (possibly negated) propositions.
    fn add_rules(
        &mut self,
        def: &crate::system::Definition<'_, T>,
        req: &crate::scratch::Requirements,
        per_term: bool,
    ) -> Option<()> {
        if def.rules.len() > TABLE_RULES {
            return None;
        }
        let (mut np, mut nc) = (0usize, 0usize);
        for (r, rule) in def.rules.iter().enumerate() {
            // `a [not] b [not] and c [not] and ...` in postfix.
            let nodes: &[Node] = &rule.antecedent;
            let literal = |i: usize| -> Option<(Prop, usize)> {
                let Node::Is { input, term } = *nodes.get(i)? else {
                    return None;
                };
                let degree = u16::try_from(input as usize * req.terms_per_input + term as usize);
                let negated = nodes.get(i + 1) == Some(&Node::Not);
                Some(((degree.ok()?, negated), i + 1 + usize::from(negated)))
            };
            let mut literal = |i: usize| {
                let l = literal(i);
                if let Some(((_, true), _)) = l {
                    self.negations = true;
                }
                l
            };
            let (first, mut i) = literal(0)?;
            let rest = np;
            while i < nodes.len() {
                let (p, j) = literal(i)?;
                if nodes.get(j) != Some(&Node::And) {
                    return None;
                }
                *self.props.get_mut(np)? = p;
                np += 1;
                i = j + 1;
            }
            let mut s0 = u16::MAX;
            let more = nc;
            if per_term {
                for (i, c) in rule.consequents.iter().enumerate() {
                    let s = c.output as usize * req.implied_per_output + c.term as usize;
                    let s = u16::try_from(s).ok().filter(|&s| s != u16::MAX)?;
                    if i == 0 {
                        s0 = s;
                    } else {
                        *self.cons.get_mut(nc)? = s;
                        nc += 1;
                    }
                }
            }
            self.rows[r] = Row {
                weight: rule.weight,
                first,
                s0,
                rest: u16::try_from(rest).ok()?,
                n_rest: u16::try_from(np - rest).ok()?,
                more: u16::try_from(more).ok()?,
                n_more: u16::try_from(nc - more).ok()?,
            };
        }
        self.rules = def.rules.len();
        Some(())
    }

    /// Fires every rule of a tabled rule base: writes each firing strength to `firing` and,
    /// for maximum aggregation, raises the level of each consequent's slot in `implied` to it.
    /// `false` (and nothing written) if the rules are not tabled.
    #[inline]
    pub(crate) fn fire(
        &self,
        conjunction: TNorm,
        degrees: &[T],
        firing: &mut [T],
        implied: &mut [Implied<T>],
    ) -> bool {
        if !self.rules_on {
            return false;
        }
        // One loop per common T-norm, so the inner `and` is a single instruction.
        match (conjunction, self.negations, self.no_negative_zero) {
            (TNorm::Minimum, false, true) => {
                self.fire_with::<false, true, _>(Real::min, degrees, firing, implied);
            }
            (TNorm::Minimum, true, true) => {
                self.fire_with::<true, true, _>(Real::min, degrees, firing, implied);
            }
            (TNorm::AlgebraicProduct, false, true) => {
                self.fire_with::<false, true, _>(|a, b| a * b, degrees, firing, implied);
            }
            (TNorm::Minimum, false, false) => {
                self.fire_with::<false, false, _>(Real::min, degrees, firing, implied);
            }
            (t, _, _) => {
                self.fire_with::<true, false, _>(|a, b| t.apply(a, b), degrees, firing, implied);
            }
        }
        true
    }

    /// The firing loop; `NOT`: some proposition is negated; `EXACT_ZERO`: `and(a, d)` is
    /// `+0` whenever `a` or `d` is (minimum and product of degrees that are never `-0`), so
    /// no zero needs choosing: the same bits as choosing it.
    #[inline]
    fn fire_with<const NOT: bool, const EXACT_ZERO: bool, A: Fn(T, T) -> T>(
        &self,
        and: A,
        degrees: &[T],
        firing: &mut [T],
        implied: &mut [Implied<T>],
    ) {
        let rows = self.rows.get(..self.rules).unwrap_or(&[]);
        let degree = |(p, negated): Prop| {
            let d = degrees.get(p as usize).copied().unwrap_or(T::ZERO);
            if NOT && negated { T::ONE - d } else { d }
        };
        // Without a branch on the degrees (they change every call): every T-norm has
        // T(0, x) = 0, so a zero degree is chosen as 0 rather than branched on, and a zero
        // strength leaves a level as it is (levels are never below 0).
        let zero_or = |d: T, v: T| core::hint::select_unpredictable(d > T::ZERO, v, T::ZERO);
        for (row, strength) in rows.iter().zip(firing.iter_mut()) {
            let mut acc = degree(row.first);
            if row.n_rest != 0 {
                let r = row.rest as usize;
                for &q in self.props.get(r..r + row.n_rest as usize).unwrap_or(&[]) {
                    let d = degree(q);
                    acc = if EXACT_ZERO {
                        and(acc, d)
                    } else {
                        zero_or(acc, zero_or(d, and(acc, d)))
                    };
                }
            }
            let w = acc * row.weight;
            *strength = w;
            let raise = |slot: &mut Implied<T>| {
                slot.level = core::hint::select_unpredictable(w > slot.level, w, slot.level);
            };
            if let Some(slot) = implied.get_mut(row.s0 as usize) {
                raise(slot);
            }
            if row.n_more != 0 {
                let m = row.more as usize;
                for &s in self.cons.get(m..m + row.n_more as usize).unwrap_or(&[]) {
                    if let Some(slot) = implied.get_mut(s as usize) {
                        raise(slot);
                    }
                }
            }
        }
    }

    /// Tables every output the cuts serve: centroid or bisector, every term piecewise linear
    /// and not a singleton, and (from `per_term`) maximum aggregation and no consequent hedges.
    fn add_cuts(&mut self, def: &crate::system::Definition<'_, T>, per_term: bool) {
        let t = self;
        if !per_term
            || !matches!(
                def.operators.implication,
                TNorm::Minimum | TNorm::AlgebraicProduct
            )
        {
            return;
        }
        let (mut nc, mut ne) = (0usize, 0usize);
        for (o, var) in def.outputs.iter().enumerate().take(TABLE_OUTPUTS) {
            if !matches!(
                var.defuzzifier,
                Defuzzifier::Centroid | Defuzzifier::Bisector
            ) || var.terms.iter().any(|term| {
                matches!(term.membership, MembershipFunction::Singleton { .. })
                    || term.membership.polyline().is_none()
            }) {
                continue;
            }
            let (lo, hi) = (var.universe.min, var.universe.max);
            // Every vertex inside the universe, and its ends, sorted and without repeats.
            let mut xs = [T::ZERO; TABLE_CUTS + 1];
            xs[0] = lo;
            xs[1] = hi;
            let mut n = 2usize;
            let mut fits = true;
            for term in var.terms.iter() {
                let Some(pl) = term.membership.polyline() else {
                    continue;
                };
                for &(x, _) in pl.points() {
                    if x > lo && x < hi && !xs[..n].contains(&x) {
                        if n == xs.len() {
                            fits = false;
                            break;
                        }
                        xs[n] = x;
                        n += 1;
                    }
                }
            }
            if !fits || nc + n - 1 > TABLE_CUTS {
                continue;
            }
            let xs = &mut xs[..n];
            for i in 1..n {
                let mut j = i;
                while j > 0 && xs[j - 1] > xs[j] {
                    xs.swap(j - 1, j);
                    j -= 1;
                }
            }
            let (c0, e0) = (nc, ne);
            for w in xs.windows(2) {
                let (xa, xb) = (w[0], w[1]);
                let start = ne;
                for (ti, term) in var.terms.iter().enumerate() {
                    let Some(pl) = term.membership.polyline() else {
                        continue;
                    };
                    let (ya, yb) = piece_ends(&pl, xa, xb);
                    if ya <= T::ZERO && yb <= T::ZERO {
                        continue;
                    }
                    if ne == TABLE_ENTRIES || ne - start == CUT_TERMS {
                        fits = false;
                        break;
                    }
                    t.lines[ne] = (ya, yb, (yb - ya) / (xb - xa));
                    t.terms[ne] = ti as u8;
                    ne += 1;
                }
                if !fits {
                    break;
                }
                t.cuts[nc] = (xa, xb);
                t.first[nc] = start as u8;
                nc += 1;
                t.first[nc] = ne as u8;
            }
            if fits {
                t.outputs[o] = (c0 as u8, nc as u8);
            } else {
                nc = c0;
                ne = e0;
                t.first[nc] = ne as u8;
            }
        }
    }

    /// The centroid or bisector of output `o` from the levels of its terms (`slots[t]` holds
    /// term `t`'s), `None` if `o` is not tabled; the inner `None` is an empty set.
    #[allow(clippy::option_option)]
    #[inline]
    pub(crate) fn defuzzify(
        &self,
        o: usize,
        slots: &[Implied<T>],
        method: Defuzzifier,
        product: bool,
        lo: T,
        hi: T,
    ) -> Option<Option<T>> {
        let &(start, end) = self.outputs.get(o)?;
        if start == end {
            return None;
        }
        let cuts = Cuts {
            tables: self,
            range: start as usize..end as usize,
            slots,
            product,
        };
        Some(centroid_or_bisector(&cuts, method, lo, hi))
    }

    /// Visits the straight pieces of the aggregated set over the cuts `range`, left to right,
    /// until `visit` returns `false`.
    #[inline]
    fn walk<V: FnMut(T, T, T, T) -> bool>(
        &self,
        range: core::ops::Range<usize>,
        slots: &[Implied<T>],
        product: bool,
        visit: &mut V,
    ) {
        let (Some(cuts), Some(firsts)) = (
            self.cuts.get(range.clone()),
            self.first.get(range.start..=range.end),
        ) else {
            return;
        };
        let zero = (T::ZERO, T::ZERO, T::ZERO, T::ZERO);
        for (&(xa, xb), w) in cuts.iter().zip(firsts.windows(2)) {
            let entries = w[0] as usize..w[1] as usize;
            let (Some(lines), Some(terms)) =
                (self.lines.get(entries.clone()), self.terms.get(entries))
            else {
                return;
            };
            // The first two terms that are on here: (value at xa, at xb, slope, level).
            let (mut a, mut b) = (zero, zero);
            let mut m = 0usize;
            for (&(ya, yb, k), &term) in lines.iter().zip(terms) {
                let h = slots.get(term as usize).map_or(T::ZERO, |s| s.level);
                if h > T::ZERO {
                    if m == 0 {
                        a = (ya, yb, k, h);
                    } else {
                        b = (ya, yb, k, h);
                    }
                    m += 1;
                }
            }
            let go = match (m, product) {
                (0, _) => true,
                (1, true) => visit(xa, a.3 * a.0, xb, a.3 * a.1),
                (2, true) => envelope(
                    xa,
                    xb,
                    &[(a.3 * a.0, a.3 * a.1), (b.3 * b.0, b.3 * b.1)],
                    visit,
                ),
                (1, false) => one_clipped(xa, xb, a, visit),
                (2, false) => two_clipped(xa, xb, a, b, visit),
                _ => many(xa, xb, lines, terms, slots, product, visit),
            };
            if !go {
                return;
            }
        }
    }
}

/// Where the piece `(ya, yb, k)` over `[xa, xb]` meets its level `h` strictly inside.
#[inline]
fn kink<T: Real>(xa: T, xb: T, (ya, yb, k, h): (T, T, T, T)) -> Option<T> {
    if (ya < h && yb > h) || (ya > h && yb < h) {
        Some((xa + (h - ya) / k).clamp_to(xa, xb))
    } else {
        None
    }
}

/// The clipped piece `min(h, ya + k (x - xa))` at `x` inside the cut.
#[inline]
fn clipped_at<T: Real>(xa: T, (ya, _, k, h): (T, T, T, T), x: T) -> T {
    (ya + k * (x - xa)).min(h)
}

/// One piece clipped at its level: at most one kink.
#[inline]
fn one_clipped<T: Real, V: FnMut(T, T, T, T) -> bool>(
    xa: T,
    xb: T,
    (ya, yb, k, h): (T, T, T, T),
    visit: &mut V,
) -> bool {
    match kink(xa, xb, (ya, yb, k, h)) {
        None => visit(xa, ya.min(h), xb, yb.min(h)),
        Some(xc) if ya < h => visit(xa, ya, xc, h) && visit(xc, h, xb, h),
        Some(xc) => visit(xa, h, xc, h) && visit(xc, h, xb, yb),
    }
}

/// Two pieces clipped at their levels (neighbouring terms overlap: the common case): split
/// at the kinks, then the larger of two straight pieces on each part.
#[inline]
fn two_clipped<T: Real, V: FnMut(T, T, T, T) -> bool>(
    xa: T,
    xb: T,
    a: (T, T, T, T),
    b: (T, T, T, T),
    visit: &mut V,
) -> bool {
    let (a0, a1) = (a.0.min(a.3), a.1.min(a.3));
    let (b0, b1) = (b.0.min(b.3), b.1.min(b.3));
    match (kink(xa, xb, a), kink(xa, xb, b)) {
        (None, None) => envelope(xa, xb, &[(a0, a1), (b0, b1)], visit),
        (Some(x), None) => {
            let bx = clipped_at(xa, b, x);
            envelope(xa, x, &[(a0, a.3), (b0, bx)], visit)
                && envelope(x, xb, &[(a.3, a1), (bx, b1)], visit)
        }
        (None, Some(x)) => {
            let ax = clipped_at(xa, a, x);
            envelope(xa, x, &[(a0, ax), (b0, b.3)], visit)
                && envelope(x, xb, &[(ax, a1), (b.3, b1)], visit)
        }
        (Some(x), Some(y)) => {
            let (ay, bx) = (clipped_at(xa, a, y), clipped_at(xa, b, x));
            if x <= y {
                envelope(xa, x, &[(a0, a.3), (b0, bx)], visit)
                    && envelope(x, y, &[(a.3, ay), (bx, b.3)], visit)
                    && envelope(y, xb, &[(ay, a1), (b.3, b1)], visit)
            } else {
                envelope(xa, y, &[(a0, ay), (b0, b.3)], visit)
                    && envelope(y, x, &[(ay, a.3), (b.3, bx)], visit)
                    && envelope(x, xb, &[(a.3, a1), (bx, b1)], visit)
            }
        }
    }
}

/// Any number of clipped or scaled pieces on one cut.
#[inline]
fn many<T: Real, V: FnMut(T, T, T, T) -> bool>(
    xa: T,
    xb: T,
    lines: &[(T, T, T)],
    terms: &[u8],
    slots: &[Implied<T>],
    product: bool,
    visit: &mut V,
) -> bool {
    let mut on = [(T::ZERO, T::ZERO, T::ZERO, T::ZERO); CUT_TERMS];
    let mut m = 0usize;
    for (&(ya, yb, k), &term) in lines.iter().zip(terms) {
        let h = slots.get(term as usize).map_or(T::ZERO, |s| s.level);
        if h > T::ZERO && m < CUT_TERMS {
            on[m] = (ya, yb, k, h);
            m += 1;
        }
    }
    let on = &on[..m];
    let mut ls = [(T::ZERO, T::ZERO); CUT_TERMS];
    if product {
        for (l, &(ya, yb, _, h)) in ls.iter_mut().zip(on) {
            *l = (h * ya, h * yb);
        }
        return envelope(xa, xb, &ls[..m], visit);
    }
    // Split the cut where a piece meets its level; between splits every clipped piece is
    // straight.
    let mut ps = [xb; CUT_TERMS + 2];
    ps[0] = xa;
    let mut np = 1usize;
    for &e in on {
        if let Some(xc) = kink(xa, xb, e) {
            let mut j = np;
            while j > 1 && ps[j - 1] > xc {
                ps[j] = ps[j - 1];
                j -= 1;
            }
            ps[j] = xc;
            np += 1;
        }
    }
    ps[np] = xb;
    for (l, e) in ls.iter_mut().zip(on) {
        l.1 = e.0.min(e.3);
    }
    for j in 0..np {
        let (p, q) = (ps[j], ps[j + 1]);
        for (l, &e) in ls.iter_mut().zip(on) {
            let y = if j + 1 == np {
                e.1.min(e.3)
            } else {
                clipped_at(xa, e, q)
            };
            *l = (l.1, y);
        }
        if q > p && !envelope(p, q, &ls[..m], visit) {
            return false;
        }
    }
    true
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::{Ramps, Tables, try_exact};
    use crate::defuzz::{Aggregate, Defuzzifier, Implied};
    use crate::membership::MembershipFunction as Mf;
    use crate::operators::{SNorm, TNorm};
    use crate::seq::{Seq, Text};
    use crate::system::{Definition, Operators};
    use crate::variable::{NoRuleFired, OutputVariable, Term, Universe};
    use alloc::vec;
    use alloc::vec::Vec;

    fn cut_tables(def: &Definition<'_, f64>, per_term: bool) -> Tables<f64> {
        let mut t = Tables::empty();
        t.add_cuts(def, per_term);
        t
    }

    /// xorshift64*: reproducible without a dependency.
    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
        fn below(&mut self, n: usize) -> usize {
            (self.unit() * n as f64) as usize % n
        }
    }

    fn shape(r: &mut Rng) -> Mf<'static, f64> {
        let a = r.range(-3.0, 11.0);
        let (w1, w2, w3) = (r.range(0.0, 4.0), r.range(0.0, 4.0), r.range(0.1, 4.0));
        match r.below(7) {
            0 => Mf::Triangle {
                left: a,
                peak: a + w1,
                right: a + w1 + w3,
            },
            1 => Mf::Trapezoid {
                a,
                b: a + w1,
                c: a + w1 + w2,
                d: a + w1 + w2 + w3,
            },
            2 => Mf::Trapezoid {
                a: f64::NEG_INFINITY,
                b: f64::NEG_INFINITY,
                c: a,
                d: a + w3,
            },
            3 => Mf::Trapezoid {
                a,
                b: a + w3,
                c: f64::INFINITY,
                d: f64::INFINITY,
            },
            4 => {
                if r.unit() < 0.5 {
                    Mf::Ramp {
                        start: a,
                        end: a + w3,
                    }
                } else {
                    Mf::Ramp {
                        start: a + w3,
                        end: a,
                    }
                }
            }
            5 => Mf::Rectangle {
                start: a,
                end: a + w3,
            },
            _ => {
                let mut x = a;
                let pts: Vec<(f64, f64)> = (0..2 + r.below(4))
                    .map(|_| {
                        x += r.range(0.0, 2.0);
                        (x, if r.unit() < 0.2 { 1.0 } else { r.unit() })
                    })
                    .collect();
                Mf::PiecewiseLinear {
                    points: Seq::Owned(pts),
                }
            }
        }
    }

    /// The precomputed cuts give what the event sweep gives, for random shapes and levels:
    /// both are exact, so they agree to rounding.
    #[test]
    fn tables_agree_with_the_event_sweep() {
        let mut r = Rng(0x9e37_79b9_7f4a_7c15);
        let mut checked = 0;
        for case in 0..3000 {
            let n = 1 + r.below(6);
            let terms: Vec<Term<'static, f64>> = (0..n)
                .map(|i| Term {
                    name: Text::Owned(alloc::format!("t{i}")),
                    membership: shape(&mut r),
                })
                .collect();
            let product = case % 3 == 0;
            let method = if case % 2 == 0 {
                Defuzzifier::Centroid
            } else {
                Defuzzifier::Bisector
            };
            let def = Definition {
                name: Text::Borrowed("t"),
                inputs: Seq::Borrowed(&[]),
                outputs: Seq::Owned(vec![OutputVariable {
                    name: Text::Borrowed("u"),
                    universe: Universe::new(0.0, 10.0),
                    terms: Seq::Owned(terms),
                    defuzzifier: method,
                    no_rule_fired: NoRuleFired::Error,
                    clamp_to_universe: false,
                }]),
                rules: Seq::Borrowed(&[]),
                operators: Operators {
                    implication: if product {
                        TNorm::AlgebraicProduct
                    } else {
                        TNorm::Minimum
                    },
                    ..Operators::MAMDANI
                },
                resolution: 1000,
            };
            let tables = cut_tables(&def, true);
            let slots: Vec<Implied<f64>> = (0..n)
                .map(|t| Implied {
                    level: match r.below(4) {
                        0 => 0.0,
                        1 => 1.0,
                        _ => r.range(0.0, 1.0),
                    },
                    term: t as u8,
                    consequent: 0,
                    rule: u32::MAX,
                })
                .collect();
            let agg = Aggregate {
                output: &def.outputs[0],
                rules: &[],
                implied: &slots,
                implication: def.operators.implication,
                aggregation: SNorm::Maximum,
            };
            let mut verts = vec![(0.0, 0.0); 256];
            let fast = tables.defuzzify(0, &slots, method, product, 0.0, 10.0);
            let sweep = try_exact(&agg, method, &mut verts);
            // Past their capacities either path declines.
            let (Some(fast), Some(sweep)) = (fast, sweep) else {
                continue;
            };
            match (fast, sweep) {
                (Some(a), Some(b)) => {
                    // A bisector where the set is ~0 is not unique.
                    if method == Defuzzifier::Bisector && agg.degree(b) < 1e-6 {
                        continue;
                    }
                    assert!(
                        (a - b).abs() <= 1e-11,
                        "case {case}: tables {a} vs sweep {b}, {slots:?} {:?}",
                        def.outputs[0].terms
                    );
                    checked += 1;
                }
                (None, None) => {}
                (a, b) => panic!("case {case}: tables {a:?} vs sweep {b:?}"),
            }
        }
        assert!(checked > 2000, "only {checked} cases compared");
    }

    /// The rule table fires as the stack evaluator does, bit for bit, for every T-norm;
    /// antecedents it cannot hold are refused.
    #[test]
    fn tabled_input_terms_have_the_degrees_of_their_shapes_to_the_bit() {
        let inf = f64::INFINITY;
        let mut r = Rng(0x9e37_79b9_7f4a_7c15);
        let mut shoulders = 0;
        for case in 0..4000 {
            let a = r.range(-3.0, 3.0);
            let w: Vec<f64> = (0..3)
                .map(|_| {
                    if r.below(5) == 0 {
                        0.0
                    } else {
                        r.range(0.0, 2.0)
                    }
                })
                .collect();
            let (b, c, d) = (a + w[0], a + w[0] + w[1], a + w[0] + w[1] + w[2]);
            let mf = match case % 5 {
                0 => Mf::Triangle {
                    left: a,
                    peak: b,
                    right: c,
                },
                1 => Mf::Trapezoid { a, b, c, d },
                2 => Mf::Trapezoid {
                    a: -inf,
                    b: -inf,
                    c,
                    d,
                },
                3 => Mf::Trapezoid {
                    a,
                    b,
                    c: inf,
                    d: inf,
                },
                _ => Mf::Trapezoid {
                    a: -inf,
                    b,
                    c,
                    d: inf,
                },
            };
            let ramps = Ramps::of(&mf).unwrap();
            shoulders += usize::from(matches!(ramps, Ramps::Falling(..) | Ramps::Rising(..)));
            // Every vertex, just beside it, and points all over.
            let mut xs: Vec<f64> = [a, b, c, d]
                .iter()
                .flat_map(|&v| [v, v.next_down(), v.next_up()])
                .collect();
            xs.extend((0..20).map(|_| r.range(-6.0, 12.0)));
            for x in xs {
                assert_eq!(
                    ramps.degree(x).to_bits(),
                    mf.degree(x).to_bits(),
                    "{mf:?} at {x}"
                );
            }
        }
        assert_eq!(shoulders, 1600);
        assert!(
            Ramps::of(&Mf::Gaussian {
                mean: 0.0,
                sigma: 1.0
            })
            .is_none()
        );
    }

    #[test]
    fn rule_table_fires_like_the_stack_evaluator() {
        use crate::rule::{Consequent, MAX_ANTECEDENT_DEPTH, Node, Rule};
        use crate::scratch::Requirements;
        let norms = [
            TNorm::Minimum,
            TNorm::AlgebraicProduct,
            TNorm::BoundedDifference,
            TNorm::DrasticProduct,
            TNorm::EinsteinProduct,
            TNorm::HamacherProduct,
            TNorm::NilpotentMinimum,
        ];
        let mut r = Rng(0x2545_f491_4f6c_dd1d);
        let (inputs, stride, outputs, slots_per) = (3usize, 4usize, 2usize, 5usize);
        for case in 0..400 {
            let rules: Vec<Rule<'static, f64>> = (0..=r.below(12))
                .map(|_| {
                    let mut nodes = Vec::new();
                    for k in 0..=r.below(4) {
                        nodes.push(Node::is(r.below(inputs) as u8, r.below(stride) as u8));
                        if r.unit() < 0.3 {
                            nodes.push(Node::Not);
                        }
                        if k > 0 {
                            nodes.push(Node::And);
                        }
                    }
                    let cons = (0..=r.below(2))
                        .map(|_| Consequent::new(r.below(outputs) as u8, r.below(slots_per) as u8))
                        .collect();
                    Rule {
                        antecedent: Seq::Owned(nodes),
                        consequents: Seq::Owned(cons),
                        weight: if r.unit() < 0.5 { 1.0 } else { r.unit() },
                    }
                })
                .collect();
            let operators = Operators {
                conjunction: norms[case % norms.len()],
                ..Operators::MAMDANI
            };
            let def = Definition {
                name: Text::Borrowed("r"),
                inputs: Seq::Borrowed(&[]),
                outputs: Seq::Borrowed(&[]),
                rules: Seq::Owned(rules),
                operators,
                resolution: 1000,
            };
            let req = Requirements {
                rules: def.rules.len(),
                inputs,
                outputs,
                terms_per_input: stride,
                implied_per_output: slots_per,
                breakpoints: 0,
                pairs: 0,
            };
            let tables = Tables::new(&def, &req, true);
            let degrees: Vec<f64> = (0..inputs * stride)
                .map(|_| match r.below(4) {
                    0 => 0.0,
                    1 => 1.0,
                    _ => r.unit(),
                })
                .collect();
            let mut firing = vec![-1.0; def.rules.len()];
            let mut implied = vec![Implied::EMPTY; outputs * slots_per];
            assert!(tables.fire(operators.conjunction, &degrees, &mut firing, &mut implied));
            let mut levels = vec![0.0f64; outputs * slots_per];
            let mut stack = [0.0; MAX_ANTECEDENT_DEPTH];
            for (rule, &w) in def.rules.iter().zip(&firing) {
                let expected = crate::system::eval_antecedent(
                    &rule.antecedent,
                    &degrees,
                    stride,
                    operators,
                    &mut stack,
                ) * rule.weight;
                assert_eq!(
                    w.to_bits(),
                    expected.to_bits(),
                    "case {case}: {:?}",
                    rule.antecedent
                );
                for c in rule.consequents.iter() {
                    let s = c.output as usize * slots_per + c.term as usize;
                    if w > 0.0 {
                        levels[s] = levels[s].max(w);
                    }
                }
            }
            let got: Vec<u64> = implied.iter().map(|s| s.level.to_bits()).collect();
            let levels: Vec<u64> = levels.iter().map(|l| l.to_bits()).collect();
            assert_eq!(got, levels, "case {case}");
        }
        // `a or b` and `not (a and b)` are not conjunctions of literals.
        for nodes in [
            vec![Node::is(0, 0), Node::is(0, 1), Node::Or],
            vec![Node::is(0, 0), Node::is(0, 1), Node::And, Node::Not],
            vec![Node::is(0, 0), Node::Not, Node::Not],
        ] {
            let def = Definition {
                name: Text::Borrowed("r"),
                inputs: Seq::Borrowed(&[]),
                outputs: Seq::Borrowed(&[]),
                rules: Seq::Owned(vec![Rule {
                    antecedent: Seq::Owned(nodes),
                    consequents: Seq::Owned(vec![Consequent::new(0, 0)]),
                    weight: 1.0,
                }]),
                operators: Operators::MAMDANI,
                resolution: 1000,
            };
            let req = Requirements {
                rules: 1,
                inputs: 1,
                outputs: 1,
                terms_per_input: 2,
                implied_per_output: 2,
                breakpoints: 0,
                pairs: 0,
            };
            let mut firing = [0.0];
            let mut implied = [Implied::EMPTY; 2];
            assert!(!Tables::new(&def, &req, true).fire(
                TNorm::Minimum,
                &[0.5, 0.5],
                &mut firing,
                &mut implied
            ));
        }
    }

    /// Outputs the tables cannot serve are left to the sweeps.
    #[test]
    fn tables_refuse_singletons_and_other_defuzzifiers() {
        let tri = Mf::Triangle {
            left: 0.0,
            peak: 1.0,
            right: 2.0,
        };
        let output = |m: Mf<'static, f64>, d: Defuzzifier| OutputVariable {
            name: Text::Borrowed("u"),
            universe: Universe::new(0.0, 2.0),
            terms: Seq::Owned(vec![Term {
                name: Text::Borrowed("a"),
                membership: m,
            }]),
            defuzzifier: d,
            no_rule_fired: NoRuleFired::Error,
            clamp_to_universe: false,
        };
        let def = |m, d| Definition {
            name: Text::Borrowed("t"),
            inputs: Seq::Borrowed(&[]),
            outputs: Seq::Owned(vec![output(m, d)]),
            rules: Seq::Borrowed(&[]),
            operators: Operators::MAMDANI,
            resolution: 1000,
        };
        let slots = [Implied {
            level: 0.5,
            term: 0,
            consequent: 0,
            rule: u32::MAX,
        }];
        let served = |m, d, per_term| {
            cut_tables(&def(m, d), per_term)
                .defuzzify(0, &slots, d, false, 0.0, 2.0)
                .is_some()
        };
        assert!(served(tri.clone(), Defuzzifier::Centroid, true));
        assert!(!served(tri.clone(), Defuzzifier::Centroid, false));
        assert!(!served(tri.clone(), Defuzzifier::MeanOfMaximum, true));
        assert!(!served(
            Mf::Singleton { value: 1.0 },
            Defuzzifier::Centroid,
            true
        ));
        assert!(!served(
            Mf::Gaussian {
                mean: 1.0,
                sigma: 0.5
            },
            Defuzzifier::Centroid,
            true
        ));
        // Triangle clipped at 0.5 over [0, 2]: centroid 1 by symmetry.
        let c = cut_tables(&def(tri, Defuzzifier::Centroid), true).defuzzify(
            0,
            &slots,
            Defuzzifier::Centroid,
            false,
            0.0,
            2.0,
        );
        assert_eq!(c, Some(Some(1.0)));
    }
}
