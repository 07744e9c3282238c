//! Linear schemes as data: an arity and, per output slot, a mask of (offset, weight) pairs.
//!
//! Offsets are relative to vertex `P_k`; the first `vertex_slots` slots are points attached to `P_k`,
//! the others lie on edge `E_k`, in canonical order. One level of `chaikin` is
//! `[(0, ¾), (1, ¼)]`, `[(0, ¼), (1, ¾)]` with no vertex slot.

use super::{Level, Refine, Stubs};
use crate::error::Error;
use crate::frame::Frame;
use crate::kernel::store::{Cached, Store, Streaming};
use crate::kernel::threads::for_edges;
use crate::thresholds::{VERTEX_SLOT_CENTROID, WEIGHT_SUM};
use crate::{fill_padding, Padding, Phantom, Point, Topology};

/// Largest arity and largest |offset| a user rule may have: enough for any published curve scheme,
/// small enough that a typo cannot ask for a padding of millions of points.
pub const MAX_ARITY: usize = 16;
/// The largest offset, either way, that a mask may read from its vertex.
pub const MAX_OFFSET: i32 = 32;

/// A linear subdivision rule. Build one with [`LinearScheme::new`]; it is immutable.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearScheme {
    rules: Vec<Vec<(i32, f64)>>,
    vertex_slots: usize,
    padding: Padding,
    /// The masks as rows of weights over the window `P_{k−before} ..= P_{k+after}`, zeros included,
    /// so that the kernel reads a fixed run of points with no indirection.
    dense: Vec<f64>,
}

impl LinearScheme {
    /// Checks and builds a rule. `vertex_slots: None` counts the leading slots whose mask is centred on
    /// the vertex (weighted mean offset 0).
    ///
    /// ```
    /// use circlecut::LinearScheme;
    /// let chaikin = LinearScheme::new(2, vec![vec![(0, 0.75), (1, 0.25)], vec![(0, 0.25), (1, 0.75)]], None)?;
    /// assert_eq!(chaikin.vertex_slots(), 0);
    /// assert!(LinearScheme::new(2, vec![vec![(0, 0.5)], vec![(1, 1.0)]], None).is_err()); // weights must sum to 1
    /// # Ok::<(), circlecut::Error>(())
    /// ```
    pub fn new(arity: usize, rules: Vec<Vec<(i32, f64)>>, vertex_slots: Option<usize>) -> Result<Self, Error> {
        let bad = |reason: String| Err(Error::BadRule { reason });
        if !(2..=MAX_ARITY).contains(&arity) {
            return bad(format!("arity must be between 2 and {MAX_ARITY}, got {arity}"));
        }
        if rules.len() != arity {
            return bad(format!("arity {arity} needs {arity} slots, got {}", rules.len()));
        }
        for (slot, mask) in rules.iter().enumerate() {
            if mask.is_empty() {
                return bad(format!("slot {slot} has no (offset, weight) pair"));
            }
            if let Some(&(offset, _)) = mask.iter().find(|(o, _)| o.unsigned_abs() > MAX_OFFSET.unsigned_abs()) {
                return bad(format!("slot {slot}: offset {offset} is beyond ±{MAX_OFFSET}"));
            }
            if let Some(&(_, weight)) = mask.iter().find(|(_, w)| !w.is_finite()) {
                return bad(format!("slot {slot}: weight {weight} is not finite"));
            }
            let sum: f64 = mask.iter().map(|(_, w)| w).sum();
            if (sum - 1.0).abs() > WEIGHT_SUM {
                return bad(format!("slot {slot}: weights sum to {sum}, not 1 (a rule must reproduce constants)"));
            }
        }
        let vertex_slots = match vertex_slots {
            Some(v) if v < arity => v,
            Some(v) => return bad(format!("vertex_slots must be below the arity {arity}, got {v}")),
            None => {
                rules.iter().take(arity - 1).take_while(|mask| centroid(mask).abs() <= VERTEX_SLOT_CENTROID).count()
            }
        };
        let offsets = rules.iter().flatten().map(|&(o, _)| o);
        let (lo, hi) = offsets.fold((0, 0), |(lo, hi), o| (lo.min(o), hi.max(o)));
        let padding = Padding { before: (-lo) as usize, after: hi as usize };
        let window = padding.total() + 1;
        let mut dense = vec![0.0; arity * window];
        for (slot, mask) in rules.iter().enumerate() {
            for &(offset, weight) in mask {
                dense[slot * window + (offset - lo) as usize] += weight;
            }
        }
        Ok(LinearScheme { rules, vertex_slots, padding, dense })
    }

    /// Points each edge (closed) becomes.
    pub fn arity(&self) -> usize {
        self.rules.len()
    }

    /// Slots attached to a vertex rather than to an edge.
    pub fn vertex_slots(&self) -> usize {
        self.vertex_slots
    }

    /// The masks, one per slot: `(offset, weight)` pairs.
    pub fn rules(&self) -> &[Vec<(i32, f64)>] {
        &self.rules
    }

    pub(crate) fn padding(&self) -> Padding {
        self.padding
    }

    /// A built-in scheme's masks at its default parameters.
    #[cfg(test)]
    pub(crate) fn builtin(name: &str) -> LinearScheme {
        let info = crate::lookup(name).unwrap();
        let defaults: Vec<f64> = info.params.iter().map(|p| p.default).collect();
        LinearScheme::new(info.arity, info.masks_with(&defaults).unwrap(), Some(info.vertex_slots)).unwrap()
    }
}

impl Refine for LinearScheme {
    fn slots(&self) -> (usize, usize) {
        (self.vertex_slots, self.arity() - self.vertex_slots)
    }

    fn refine_inside(
        &self,
        ext: &[Point],
        edges: std::ops::Range<usize>,
        frame: Frame,
        stream: bool,
        part: &mut [Point],
    ) {
        let (a, start, end) = (self.arity(), edges.start, edges.end);
        match (self.padding.total() + 1, stream) {
            (2, false) => self.apply::<2, Cached>(ext, start, end, a, part, frame),
            (2, true) => self.apply::<2, Streaming>(ext, start, end, a, part, frame),
            (3, false) => self.apply::<3, Cached>(ext, start, end, a, part, frame),
            (3, true) => self.apply::<3, Streaming>(ext, start, end, a, part, frame),
            (4, false) => self.apply::<4, Cached>(ext, start, end, a, part, frame),
            (4, true) => self.apply::<4, Streaming>(ext, start, end, a, part, frame),
            _ => self.apply_any(ext, start, end, a, part, frame),
        }
    }

    /// One level: `ext[padding.before + i] = P_i` with the padding filled; `out` is exactly a level
    /// long (laid out as for the local rules).
    fn refine(&self, level: &Level, out: &mut [Point]) {
        let Level { ext, n, topology, frame, parallel, stream, .. } = *level;
        let (a, v) = (self.arity(), self.vertex_slots);
        let closed = topology.is_closed();
        let cut_ends = topology.keep_ends() && v == 0;
        let n_edges = if closed { n } else { n - 1 };
        let head = usize::from(cut_ends);
        let (edges, tail) = out[head..].split_at_mut(n_edges * a);
        for_edges(n_edges, a, edges, parallel, stream, |start, end, part| {
            self.refine_inside(ext, start..end, frame, stream, part)
        });
        if !closed {
            if v > 0 {
                self.apply_any(ext, n - 1, n, v, &mut tail[..v], frame);
            }
            if topology.keep_ends() {
                // The B-spline vertex rules reach the ends only up to rounding; keep them exactly.
                let (first, last) = (ext[self.padding.before], ext[self.padding.before + n - 1]);
                let end = out.len() - 1;
                out[0] = frame.to_world(first);
                out[end] = frame.to_world(last);
            }
        }
    }
}

impl LinearScheme {
    /// One level read straight from the caller's points, in their own frame: the windows inside the
    /// polygon come from `points` itself, the few that reach past an end from a small padded copy of
    /// that end — the padded copy of the whole input that [`LinearScheme::refine`] reads would cost a
    /// pass over it. The same arithmetic, window by window, as `refine` on the padded polygon.
    pub(crate) fn refine_points(
        &self,
        points: &[Point],
        topology: Topology,
        phantom: Phantom,
        parallel: bool,
        stream: bool,
        out: &mut [Point],
    ) {
        let pad = self.padding;
        let (n, a, v) = (points.len(), self.arity(), self.vertex_slots);
        // Each end copy holds this many of the polygon's points: every window that leaves the polygon
        // lies inside it.
        let reach = 2 * (pad.total() + 1);
        let closed = topology.is_closed();
        if n < 4 * reach {
            let mut ext = vec![Point::ZERO; pad.total() + n];
            ext[pad.before..pad.before + n].copy_from_slice(points);
            fill_padding(&mut ext, n, pad, topology, phantom);
            let level = Level { ext: &ext, n, topology, frame: Frame::IDENTITY, parallel, stubs: Stubs::NONE, stream };
            return self.refine(&level, out);
        }
        // ext index i holds P_{i - before}; edge k reads ext[k .. k + width]. `head` holds ext indices
        // 0 .. before + reach, `tail` holds before + n - reach .. before + n + after.
        let end_copy = |from: usize| {
            let mut small = vec![Point::ZERO; pad.total() + reach];
            small[pad.before..pad.before + reach].copy_from_slice(&points[from..from + reach]);
            if closed {
                for j in 0..pad.before {
                    small[j] = points[(from + n - pad.before + j) % n];
                }
                for j in 0..pad.after {
                    small[pad.before + reach + j] = points[(from + reach + j) % n];
                }
            } else {
                // The phantoms at a copy's own ends are the polygon's where the copy starts or ends it.
                fill_padding(&mut small, reach, pad, topology, phantom);
            }
            small
        };
        let head = end_copy(0);
        let tail_base = pad.before + n - reach;
        let tail = end_copy(n - reach);
        let tail = &tail[pad.before..];
        let n_edges = if closed { n } else { n - 1 };
        let first_kept = usize::from(topology.keep_ends() && v == 0);
        let (lo, hi) = (pad.before, (n - pad.after).min(n_edges));
        let (edges, rest) = out[first_kept..].split_at_mut(n_edges * a);
        let width = pad.total() + 1;
        self.apply_any(&head, 0, lo, a, &mut edges[..lo * a], Frame::IDENTITY);
        let inner = &points[lo - pad.before..];
        for_edges(hi - lo, a, &mut edges[lo * a..hi * a], parallel, stream, |start, end, part| match (width, stream) {
            (2, false) => self.apply::<2, Cached>(inner, start, end, a, part, Frame::IDENTITY),
            (2, true) => self.apply::<2, Streaming>(inner, start, end, a, part, Frame::IDENTITY),
            (3, false) => self.apply::<3, Cached>(inner, start, end, a, part, Frame::IDENTITY),
            (3, true) => self.apply::<3, Streaming>(inner, start, end, a, part, Frame::IDENTITY),
            (4, false) => self.apply::<4, Cached>(inner, start, end, a, part, Frame::IDENTITY),
            (4, true) => self.apply::<4, Streaming>(inner, start, end, a, part, Frame::IDENTITY),
            _ => self.apply_any(inner, start, end, a, part, Frame::IDENTITY),
        });
        self.apply_any(tail, hi - tail_base, n_edges - tail_base, a, &mut edges[hi * a..], Frame::IDENTITY);
        if !closed {
            if v > 0 {
                self.apply_any(tail, n - 1 - tail_base, n - tail_base, v, &mut rest[..v], Frame::IDENTITY);
            }
            if topology.keep_ends() {
                let end = out.len() - 1;
                out[0] = points[0];
                out[end] = points[n - 1];
            }
        }
    }

    /// Slots `0..slots` of positions `start..end`, for a window of `W` points known when compiling.
    #[inline]
    fn apply<const W: usize, S: Store>(
        &self,
        ext: &[Point],
        start: usize,
        end: usize,
        slots: usize,
        out: &mut [Point],
        frame: Frame,
    ) {
        for (k, chunk) in (start..end).zip(out.chunks_exact_mut(slots)) {
            let window: &[Point; W] = match ext[k..k + W].try_into() {
                Ok(window) => window,
                Err(_) => return,
            };
            for (point, weights) in chunk.iter_mut().zip(self.dense.chunks_exact(W)) {
                let (mut x, mut y) = (0.0, 0.0);
                for j in 0..W {
                    x += weights[j] * window[j].x;
                    y += weights[j] * window[j].y;
                }
                S::put(point, frame.to_world(Point::new(x, y)));
            }
        }
    }

    fn apply_any(&self, ext: &[Point], start: usize, end: usize, slots: usize, out: &mut [Point], frame: Frame) {
        let width = self.padding.total() + 1;
        for (k, chunk) in (start..end).zip(out.chunks_exact_mut(slots)) {
            let window = &ext[k..k + width];
            for (point, weights) in chunk.iter_mut().zip(self.dense.chunks_exact(width)) {
                let q = window.iter().zip(weights).fold(Point::ZERO, |acc, (&p, &w)| acc + p * w);
                *point = frame.to_world(q);
            }
        }
    }
}

fn centroid(mask: &[(i32, f64)]) -> f64 {
    mask.iter().map(|&(o, w)| o as f64 * w).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first level read from the caller's points equals the level of the padded copy, bit for
    /// bit, for every built-in linear rule, closed and open, with and without kept ends, on polygons
    /// long enough to take the direct path and short enough not to.
    #[test]
    fn reading_the_points_directly_equals_reading_the_padded_copy() {
        use crate::{padded, Phantom, Topology};
        let mut random = crate::testing::Lcg(99);
        let mut next = || random.unit() * 10.0 - 5.0;
        for name in ["chaikin", "dlg4", "quintic", "quartic3"] {
            let rule = LinearScheme::builtin(name);
            for n in [2usize, 3, 7, 40, 41, 1000] {
                let points: Vec<Point> = (0..n).map(|_| Point::new(next(), next())).collect();
                for topology in
                    [Topology::Closed, Topology::Open { keep_ends: true }, Topology::Open { keep_ends: false }]
                {
                    if n < topology.min_points() {
                        continue;
                    }
                    let len = crate::engine::level_len(rule.arity(), rule.vertex_slots(), n, topology).unwrap();
                    let ext = padded(&points, topology, rule.padding(), Phantom::Straight).unwrap();
                    let mut expected = vec![Point::ZERO; len];
                    let level = Level {
                        ext: &ext,
                        n,
                        topology,
                        frame: Frame::IDENTITY,
                        parallel: false,
                        stubs: Stubs::NONE,
                        stream: false,
                    };
                    rule.refine(&level, &mut expected);
                    let mut direct = vec![Point::ZERO; len];
                    rule.refine_points(&points, topology, Phantom::Straight, false, false, &mut direct);
                    assert_eq!(direct, expected, "{name} n {n} {topology:?}");
                }
            }
        }
    }

    #[test]
    fn bad_rules_are_refused_with_the_slot() {
        let err = LinearScheme::new(2, vec![vec![(0, 1.0)], vec![]], None).unwrap_err();
        assert!(err.to_string().contains("slot 1"), "{err}");
        let err = LinearScheme::new(2, vec![vec![(0, 1.0)], vec![(99, 1.0)]], None).unwrap_err();
        assert!(err.to_string().contains("offset 99"), "{err}");
        // The most negative offset has no absolute value in i32: it must not wrap past the check.
        let err = LinearScheme::new(2, vec![vec![(i32::MIN, 1.0)], vec![(0, 1.0)]], None).unwrap_err();
        assert!(err.to_string().contains("beyond ±32"), "{err}");
        let err = LinearScheme::new(2, vec![vec![(0, f64::NAN)], vec![(1, 1.0)]], None).unwrap_err();
        assert!(err.to_string().contains("not finite"), "{err}");
        assert!(LinearScheme::new(1, vec![vec![(0, 1.0)]], None).is_err());
        assert!(LinearScheme::new(2, LinearScheme::builtin("chaikin").rules().to_vec(), Some(2)).is_err());
    }

    #[test]
    fn padding_covers_the_offsets() {
        let wide = LinearScheme::new(2, vec![vec![(-3, 0.5), (0, 0.5)], vec![(4, 1.0)]], Some(0)).unwrap();
        assert_eq!(wide.padding(), Padding { before: 3, after: 4 });
    }
}
