//! `lian4`: Lian's circular-invariant 4-point corner-cutting scheme (the paper's §2, eqs. (25)–(29)),
//! with the radius factor κ of (28) read as in docs/schemes.md §3 and the adaptive Chaikin fallback.
//!
//! On edge `E_k` the circle tangent to the lines of `E_{k−1}, E_k, E_{k+1}` touches `E_k` at a foot
//! point `F` with `|P_k F| = r·tan(θ_k/2)` and `|F P_{k+1}| = r·tan(θ_{k+1}/2)`. The new points are
//! where the tangents of that circle (scaled by κ about `F`) perpendicular to `cP_k` and `cP_{k+1}`
//! cross the edge, which gives `ω = t·R / ((R + κ)(t_k + t_{k+1}))`, `R = √(t² + κ²)`: no angle, no
//! trigonometric call, and `r` cancels.

use super::{default_edges, LocalRule, Span};
use crate::kernel::store::{Cached, Store, Streaming};
use crate::kernel::with_widest_vectors;
use crate::thresholds::ZERO_LENGTH;
use crate::Point;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lian4 {
    pub kappa: f64,
    pub eps: f64,
}

/// What an edge needs of each end vertex: the direction it turns (`+1` left, `−1` right, `0` for a
/// turn with `|sin θ| ≤ ε` or a zero-length edge), `t = tan(θ/2)` and `R/(R + κ)` with
/// `R = √(t² + κ²)`, each computed once per vertex.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Turn {
    pub direction: i8,
    pub half_tan: f64,
    pub share: f64,
}

impl Lian4 {
    /// The turn at `p`. `|u||v|` comes from one square root of `|u|²|v|²`, which stays a normal
    /// number above [`ZERO_LENGTH`] in the core's frame; `tan(θ/2)` from the branch without
    /// cancellation: `|u×v|/(|u||v| + u·v)` while `u·v ≥ 0`, `(|u||v| − u·v)/|u×v|` beyond.
    #[inline]
    pub(crate) fn turn(&self, prev: Point, p: Point, next: Point) -> Turn {
        const FLAT: Turn = Turn { direction: 0, half_tan: 0.0, share: 0.0 };
        let (u, v) = (p - prev, next - p);
        let (uu, vv) = (u.length_squared(), v.length_squared());
        if !(uu >= ZERO_LENGTH * ZERO_LENGTH && vv >= ZERO_LENGTH * ZERO_LENGTH) {
            return FLAT;
        }
        let lengths = (uu * vv).sqrt();
        let (c, d) = (u.cross(v), u.dot(v));
        if c.abs() <= self.eps * lengths {
            return FLAT;
        }
        let half_tan = if d >= 0.0 { c.abs() / (lengths + d) } else { (lengths - d) / c.abs() };
        Turn { direction: if c > 0.0 { 1 } else { -1 }, half_tan, share: self.radius_share(half_tan) }
    }

    /// The two cut ratios `(ω₁, ω₂)` of an edge whose end turns are `a` and `b`: Lian's where both
    /// turn the same way, Chaikin's ¼ elsewhere, and also where `t_k + t_{k+1}` is no normal number
    /// (a turn whose tangent underflows, possible with `eps = 0`, or overflows): there `1 / sum` would
    /// not be finite and neither would the points.
    #[inline]
    pub(crate) fn weights(&self, a: &Turn, b: &Turn) -> (f64, f64) {
        let sum = a.half_tan + b.half_tan;
        if a.direction != b.direction || a.direction == 0 || !sum.is_normal() {
            return (0.25, 0.25);
        }
        let inverse = 1.0 / sum;
        (a.half_tan * a.share * inverse, b.half_tan * b.share * inverse)
    }

    /// `R/(R + κ)` with `R = √(t² + κ²)`, scaled where a square could overflow.
    #[inline]
    fn radius_share(&self, t: f64) -> f64 {
        let k = self.kappa;
        let r = if t < 1e150 && k < 1e150 {
            (t * t + k * k).sqrt()
        } else {
            let (big, small) = if t > k { (t, k) } else { (k, t) };
            big * (1.0 + (small / big) * (small / big)).sqrt()
        };
        r / (r + k)
    }
}

/// Edges per block of the two-pass loop: its vertex arrays stay in the first-level cache.
const BLOCK: usize = 256;

/// Below this κ no square in [`Lian4::turn`] can overflow once `t` is capped, so the branch-free
/// block loop computes exactly what `turn` does; above it the one-vertex-at-a-time loop runs.
const BLOCK_KAPPA: f64 = 1e100;

impl Lian4 {
    /// [`Lian4::turn`] without branches, into three arrays, for a block of vertices whose neighbours
    /// are `ext[j], ext[j + 1], ext[j + 2]`; written so that the compiler can run several lanes at
    /// once. The same arithmetic as `turn`, with `t` capped at 1e150 where `R/(R + κ)` is 1 to rounding.
    #[inline(always)]
    fn turns(
        &self,
        ext: &[Point],
        first: usize,
        count: usize,
        direction: &mut [f64],
        half_tan: &mut [f64],
        share: &mut [f64],
    ) {
        let (k, eps, floor) = (self.kappa, self.eps, ZERO_LENGTH * ZERO_LENGTH);
        let vertices = ext[first..first + count + 2].windows(3);
        for (i, w) in vertices.enumerate().take(count) {
            let (u, v) = (w[1] - w[0], w[2] - w[1]);
            let (uu, vv) = (u.length_squared(), v.length_squared());
            let lengths = (uu * vv).sqrt();
            let (c, d) = (u.cross(v), u.dot(v));
            let turning = uu >= floor && vv >= floor && c.abs() > eps * lengths;
            // One division of the chosen branch's operands, not both quotients and a choice: the same
            // value, and a division fewer per vertex (measured here: 2.3 to 1.85 ns a vertex, AVX-512).
            let (numerator, denominator) = if d >= 0.0 { (c.abs(), lengths + d) } else { (lengths - d, c.abs()) };
            let t = numerator / denominator;
            let capped = t.min(1e150);
            let r = (capped * capped + k * k).sqrt();
            direction[i] = if turning { c.signum() } else { 0.0 };
            half_tan[i] = if turning { t } else { 0.0 };
            share[i] = if turning { r / (r + k) } else { 0.0 };
        }
    }
}

with_widest_vectors! {
    /// The block loop of [`LocalRule::edges`], storing through `S`, on the widest vectors this CPU
    /// has (measured here, an AVX-512 build ran the lian4 level about 35% faster than baseline x86-64).
    /// A short run of edges (a batch's small polygons) takes blocks of [`SMALL_BLOCK`]: the block
    /// arrays are zeroed at every call, and for a few edges that costs more than the edges.
    fn blocks<S: Store>(rule: &Lian4, span: &Span<Turn>, start: usize, end: usize, part: &mut [Point]) {
        if end - start <= SMALL_BLOCK {
            block_loop::<S, { SMALL_BLOCK + 1 }>(rule, span, start, end, part)
        } else {
            block_loop::<S, { BLOCK + 1 }>(rule, span, start, end, part)
        }
    }
}

/// Edges per block when a call has no more than this many: the vertex arrays of a block of
/// [`BLOCK`] are zeroed at every call.
const SMALL_BLOCK: usize = 32;

/// [`blocks`] with arrays of `B` vertices (blocks of `B − 1` edges), inlined into each of its builds.
#[inline(always)]
fn block_loop<S: Store, const B: usize>(rule: &Lian4, span: &Span<Turn>, start: usize, end: usize, part: &mut [Point]) {
    let Span { ext, n, closed, first, frame } = *span;
    let (mut direction, mut half_tan, mut share) = ([0.0; B], [0.0; B], [0.0; B]);
    let mut k0 = start;
    while k0 < end {
        let count = (end - k0).min(B - 1);
        // Vertices k0 ..= k0 + count: the last is P₀ again at the end of a closed polygon.
        let wraps = closed && k0 + count == n;
        let computed = if wraps { count } else { count + 1 };
        rule.turns(ext, k0, computed, &mut direction, &mut half_tan, &mut share);
        if wraps {
            direction[count] = f64::from(first.direction);
            half_tan[count] = first.half_tan;
            share[count] = first.share;
        }
        let points = &ext[k0 + 1..k0 + count + 2];
        for (i, out) in part[2 * (k0 - start)..2 * (k0 - start + count)].chunks_exact_mut(2).enumerate() {
            let (p, q) = (points[i], points[i + 1]);
            let sum = half_tan[i] + half_tan[i + 1];
            let lian = direction[i] == direction[i + 1] && direction[i] != 0.0 && sum.is_normal();
            let inverse = 1.0 / sum;
            let w1 = if lian { half_tan[i] * share[i] * inverse } else { 0.25 };
            let w2 = if lian { half_tan[i + 1] * share[i + 1] * inverse } else { 0.25 };
            S::put(&mut out[0], frame.to_world(p.lerp(q, w1)));
            S::put(&mut out[1], frame.to_world(q.lerp(p, w2)));
        }
        k0 += count;
    }
}

impl LocalRule for Lian4 {
    type Vertex = Turn;
    const VERTEX_SLOTS: usize = 0;
    const EDGE_SLOTS: usize = 2;

    /// Two passes over blocks of edges: every vertex's turn into arrays, then every edge's cut, each
    /// a loop without data-dependent branches.
    fn edges(&self, span: &Span<Turn>, edges: std::ops::Range<usize>, part: &mut [Point], stream: bool) {
        if self.kappa > BLOCK_KAPPA {
            return default_edges(self, span, edges, part);
        }
        if stream {
            blocks::<Streaming>(self, span, edges.start, edges.end, part)
        } else {
            blocks::<Cached>(self, span, edges.start, edges.end, part)
        }
    }

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> Turn {
        self.turn(prev, p, next)
    }

    fn flat(&self, _prev: Point, _p: Point, _next: Point) -> Turn {
        Turn { direction: 0, half_tan: 0.0, share: 0.0 }
    }

    #[inline]
    fn edge_points(&self, p: Point, q: Point, vp: &Turn, vq: &Turn, out: &mut [Point]) {
        let (w1, w2) = self.weights(vp, vq);
        out[0] = p.lerp(q, w1);
        out[1] = q.lerp(p, w2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const RULE: Lian4 = Lian4 { kappa: 1.0, eps: 1e-12 };

    fn turn_of_angle(theta: f64) -> Turn {
        RULE.turn(Point::new(-1.0, 0.0), Point::ZERO, Point::new(theta.cos(), theta.sin()))
    }

    #[test]
    fn kappa_one_is_the_papers_equation_29() {
        let rule = Lian4 { kappa: 1.0, eps: 1e-12 };
        for &(ta, tb) in &[(0.3, 0.4), (1.0, 2.0), (PI / 2.0, PI / 2.0), (2.9, 0.1)] {
            let (w1, w2) = rule.weights(&turn_of_angle(ta), &turn_of_angle(tb));
            // (29) with α = π − θ: ω₁ = tan(θ_k/4) / (cos(θ_k/2)(tan(θ_k/2) + tan(θ_{k+1}/2))).
            let denominator = (ta / 2.0).tan() + (tb / 2.0).tan();
            let e1 = (ta / 4.0).tan() / ((ta / 2.0).cos() * denominator);
            let e2 = (tb / 4.0).tan() / ((tb / 2.0).cos() * denominator);
            assert!((w1 - e1).abs() < 1e-14 && (w2 - e2).abs() < 1e-14, "{ta} {tb}: {w1} {e1} {w2} {e2}");
        }
    }

    #[test]
    fn square_cuts_like_the_octagon() {
        // On a square the new points are the corners of the regular octagon around the same incircle:
        // each cut is (2 − √2)/2 of an edge.
        let rule = Lian4 { kappa: 1.0, eps: 1e-12 };
        let t = turn_of_angle(PI / 2.0);
        let (w1, w2) = rule.weights(&t, &t);
        let expected = (2.0 - 2f64.sqrt()) / 2.0;
        assert!((w1 - expected).abs() < 1e-15 && (w2 - expected).abs() < 1e-15);
    }

    #[test]
    fn opposite_turns_and_flat_vertices_fall_back_to_chaikin() {
        let rule = Lian4 { kappa: 1.0, eps: 1e-12 };
        let left = turn_of_angle(0.5);
        let right = turn_of_angle(-0.5);
        assert_eq!(rule.weights(&left, &right), (0.25, 0.25));
        assert_eq!(rule.weights(&left, &turn_of_angle(0.0)), (0.25, 0.25));
        let repeated = rule.turn(Point::ZERO, Point::ZERO, Point::new(1.0, 0.0));
        assert_eq!(rule.weights(&left, &repeated), (0.25, 0.25));
    }

    #[test]
    fn weights_stay_in_the_corner_cutting_bounds_for_every_kappa() {
        for &kappa in &[1e-3, 0.5, 0.9, 1.0, 1.1, 10.0, 1e6, 1e200] {
            // As κ grows ω₁ + ω₂ falls to ½ (reached in rounding by κ = 1e200).
            let low = if kappa > 1e100 { 0.5 - 1e-15 } else { 0.5 };
            let rule = Lian4 { kappa, eps: 1e-12 };
            let turn = |theta: f64| rule.turn(Point::new(-1.0, 0.0), Point::ZERO, Point::new(theta.cos(), theta.sin()));
            for i in 1..40 {
                for j in 1..40 {
                    let (w1, w2) = rule.weights(&turn(i as f64 * 0.078), &turn(j as f64 * 0.078));
                    assert!(w1 > 0.0 && w2 > 0.0 && w1 + w2 > low && w1 + w2 < 1.0, "{kappa} {i} {j}");
                }
            }
        }
    }

    #[test]
    fn the_block_loop_gives_the_one_vertex_loop_bit_for_bit() {
        use crate::frame::Frame;
        use crate::rules::{default_edges, LocalRule, Span};
        // Integer-grid data: repeated, collinear, reflex and hairpin vertices among convex ones.
        let mut random = crate::testing::Lcg(12345);
        let mut next = || ((random.next_u64() >> 33) % 7) as f64 - 3.0;
        for &(n, kappa) in &[(3usize, 1.0), (700, 1.0), (1500, 0.5), (1025, 1.7)] {
            let rule = Lian4 { kappa, eps: 1e-12 };
            let mut ext: Vec<Point> = (0..n + 2).map(|_| Point::new(next(), next())).collect();
            for closed in [true, false] {
                if closed {
                    ext[0] = ext[n];
                    ext[n + 1] = ext[1];
                }
                let first = rule.vertex(ext[0], ext[1], ext[2]);
                let edges = if closed { n } else { n - 1 };
                for (start, end) in [(0, edges), (1, edges), (0, edges / 2 + 1)] {
                    let span = Span { ext: &ext, n, closed, first: &first, frame: Frame::IDENTITY };
                    let mut plain = vec![Point::ZERO; 2 * (end - start)];
                    default_edges(&rule, &span, start..end, &mut plain);
                    for stream in [false, true] {
                        // Streaming stores need 16-byte aligned points: the system allocator's blocks are.
                        let mut block = crate::kernel::buffers::zeroed(2 * (end - start));
                        assert_eq!(block.as_ptr() as usize % 16, 0);
                        rule.edges(&span, start..end, &mut block, stream);
                        crate::kernel::store::fence();
                        assert_eq!(block, plain, "n {n} closed {closed} {start}..{end} stream {stream}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_reversal_turn_has_a_finite_half_tangent_branch() {
        let t = RULE.turn(Point::new(-1.0, 0.0), Point::ZERO, Point::new(-1.0, 1e-9));
        assert!(t.half_tan.is_finite() && t.half_tan > 1e8 && t.direction == 1);
    }
}
