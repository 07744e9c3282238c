//! Levels by accuracy span by span: each edge of the input (a *span*) is refined only as deep as
//! its own bound needs, and (with a `max_segment`) until its own edges are short enough
//! (docs/schemes.md, "Levels by accuracy").
//!
//! A local rule makes a point of the next level from a fixed neighbourhood of the level before, so
//! a run of neighbouring spans, held with a margin of points on each side ([`Piece`]), makes its
//! own next level with the same arithmetic as the whole curve: every point of a piece is the
//! engine's point of that level, bit for bit (tested). Two passes:
//!
//! 1. **Measure.** Every run of spans still short of the tolerance makes its next level; each span's
//!    distance between the two levels (its own points against the other level, as
//!    [`crate::level_distance`] measures a whole curve) gives its bound, `d / (1 − r)` with `r` its
//!    own last ratio (at least [`SLOWEST_DECAY`]). A span is done at the first level whose bound,
//!    and its neighbours', is within `tolerance / 2`, and whose edges are no longer than
//!    `max_segment`.
//! 2. **Make.** The depths are graded (neighbours differ by at most one level), and each span's
//!    points are taken from its level as the runs descend again. Where two depths meet, the gap
//!    between the joint and the finer level there is measured and added to the bound.
//!
//! With a tolerance alone, the chosen points are thinned (Douglas–Peucker) within what the bound
//! leaves of it. A curve whose joints would use up the tolerance, or join two depths by an edge
//! longer than `max_segment` (never seen on real data, but not excluded), is left to the uniform
//! levels of [`crate::accuracy`].

use crate::accuracy::{segment_distance_squared, Chosen};
use crate::engine::next_stubs;
use crate::error::Error;
use crate::frame::Frame;
use crate::rules::{Level, Stubs};
use crate::simplify::simplify_within;
use crate::thresholds::{MAX_LEVELS, SEGMENT_SHARE, SLOWEST_DECAY, SPAN_SHARE, UNSETTLED_DECAY, UNSETTLED_LEVELS};
use crate::{fill_padding, Point, Scheme, Topology};

/// Curves of fewer spans take uniform levels: a piece's margins would cost more than its depth saves.
pub(crate) const MIN_SPANS: usize = 32;

/// The curve's layout, the same at every level: arity, the kept first point of an open corner
/// cutter (`off`), and the margins a piece holds before and after its spans.
#[derive(Clone, Copy)]
struct Shape<'a> {
    scheme: &'a Scheme,
    topology: Topology,
    arity: usize,
    off: usize,
    spans: usize,
    before: isize,
    after: isize,
    /// A corner cutter with kept ends: its end stubs run straight (see [`Stubs`]).
    cuts_ends: bool,
}

impl<'a> Shape<'a> {
    fn new(scheme: &'a Scheme, topology: Topology, n: usize) -> Shape<'a> {
        let (a, pad) = (scheme.arity(), scheme.padding());
        let off = usize::from(topology.keep_ends() && scheme.vertex_slots() == 0);
        let spans = if topology.is_closed() { n } else { n - 1 };
        // A piece's next level is exact where each edge's neighbourhood (`before` points before its
        // first, `after + 2` after) lies in the piece: margins `m` with `a·(m − need) ≥ m` keep
        // their size from level to level. Measuring reads `a + 1` fine points beyond a span, a joint
        // `2a`; one more for safety.
        let need = |pad: usize| (a * pad).div_ceil(a - 1);
        let before = need(pad.before).max(2 * a + 1) + 1;
        let after = need(pad.after + 2).max(2 * a + 1) + 1;
        let cuts_ends = topology.keep_ends() && scheme.vertex_slots() == 0 && !scheme.is_linear();
        Shape { scheme, topology, arity: a, off, spans, before: before as isize, after: after as isize, cuts_ends }
    }

    fn closed(&self) -> bool {
        self.topology.is_closed()
    }

    /// Where each span starts at the next level, from where it starts at this one (`starts[spans]`:
    /// the level's size).
    fn next_starts(&self, starts: &[usize]) -> Option<Vec<usize>> {
        let n = starts[self.spans];
        let size = self.scheme.level_len(n, self.topology)?;
        let mut next = Vec::with_capacity(starts.len());
        next.push(0);
        for &start in &starts[1..self.spans] {
            next.push(self.off + self.arity * start);
        }
        next.push(size);
        Some(next)
    }

    /// The window of points a piece of spans `s0 .. s1` holds at a level (`starts` its span starts):
    /// from `before` points ahead of its first span to `after` past its last, clamped to an open
    /// curve's ends.
    fn window(&self, s0: usize, s1: usize, starts: &[usize]) -> (isize, isize) {
        let (lo, hi) = (starts[s0] as isize - self.before, starts[s1] as isize + self.after);
        if self.closed() {
            (lo, hi)
        } else {
            (lo.max(0), hi.min(starts[self.spans] as isize))
        }
    }
}

/// A run of spans `s0 .. s1` at one level: the level's points from global index `start` on (a
/// closed curve's indices run on past its ends, unwrapped), in the curve's local frame.
struct Piece {
    s0: usize,
    s1: usize,
    start: isize,
    points: Vec<Point>,
}

impl Piece {
    fn at(&self, global: isize) -> Point {
        self.points[(global - self.start) as usize]
    }

    fn end(&self) -> isize {
        self.start + self.points.len() as isize
    }

    /// The piece of spans `t0 .. t1` (inside this one) at the same level.
    fn part(&self, shape: &Shape, t0: usize, t1: usize, starts: &[usize]) -> Piece {
        let (lo, hi) = shape.window(t0, t1, starts);
        let points = self.points[(lo - self.start) as usize..(hi - self.start) as usize].to_vec();
        Piece { s0: t0, s1: t1, start: lo, points }
    }
}

/// Level 0 of the whole curve as one piece: a closed curve's window wraps round.
fn first_piece(shape: &Shape, local: &[Point], starts: &[usize]) -> Piece {
    let n = local.len() as isize;
    let (lo, hi) = shape.window(0, shape.spans, starts);
    let points = (lo..hi).map(|i| local[i.rem_euclid(n) as usize]).collect();
    Piece { s0: 0, s1: shape.spans, start: lo, points }
}

/// The next level of `piece`'s spans with their margins (`starts`, `next`: the span starts at the
/// two levels; `stubs`: the kept ends' stub length at this level). Inside a curve the rule's inside
/// loop runs on the piece as it is; a piece that reaches a true end of an open curve runs the whole
/// rule on it, padded at that end as the curve is and with that end's stubs, and its other end's
/// points, which a made-up end spoils, lie outside the window kept.
fn advance(shape: &Shape, piece: &Piece, starts: &[usize], next: &[usize], stubs: usize) -> Piece {
    let Shape { scheme, topology, arity: a, off, .. } = *shape;
    let pad = scheme.padding();
    let (lo, hi) = shape.window(piece.s0, piece.s1, next);
    let len = piece.points.len();
    let head = !shape.closed() && piece.start == 0;
    let tail = !shape.closed() && piece.end() == starts[shape.spans] as isize;
    let (made, made_start) = if !head && !tail {
        let edges = len - pad.total() - 1;
        let mut part = vec![Point::ZERO; edges * a];
        scheme.refine_inside(&piece.points, 0..edges, Frame::IDENTITY, false, &mut part);
        (part, off as isize + a as isize * (piece.start + pad.before as isize))
    } else {
        let mut ext = vec![Point::ZERO; pad.total() + len];
        ext[pad.before..pad.before + len].copy_from_slice(&piece.points);
        fill_padding(&mut ext, len, pad, topology, scheme.phantom());
        let size = scheme.level_len(len, topology).unwrap_or(0);
        let mut out = vec![Point::ZERO; size];
        let stubs = if shape.cuts_ends {
            Stubs { first: if head { stubs } else { 0 }, last: if tail { stubs } else { 0 } }
        } else {
            Stubs::NONE
        };
        let level =
            Level { ext: &ext, n: len, topology, frame: Frame::IDENTITY, parallel: false, stubs, stream: false };
        scheme.refine(&level, &mut out);
        (out, a as isize * piece.start)
    };
    let points = made[(lo - made_start) as usize..(hi - made_start) as usize].to_vec();
    Piece { s0: piece.s0, s1: piece.s1, start: lo, points }
}

/// The square of each span's distance between a piece (`coarse`, span starts `starts`) and its next
/// level (`fine`, `next`): each fine point of the span against the coarse edge it comes from and its
/// two neighbours, each coarse point against the `2a + 3` fine edges around its own points — what
/// [`crate::level_distance`] takes over a whole curve, here span by span.
fn span_distances(shape: &Shape, coarse: &Piece, fine: &Piece, starts: &[usize], next: &[usize]) -> Vec<f64> {
    let (a, off, closed) = (shape.arity as isize, shape.off as isize, shape.closed());
    let (n, m) = (starts[shape.spans] as isize, next[shape.spans] as isize);
    // Open curves clamp to the edges there are; closed ones run on, unwrapped, into the margins.
    let coarse_edge = |k: isize| if closed { k } else { k.clamp(0, n - 2) };
    let fine_edge = |k: isize| if closed { k } else { k.clamp(0, m - 2) };
    (coarse.s0..coarse.s1)
        .map(|s| {
            let mut worst = 0.0f64;
            for i in next[s] as isize..next[s + 1] as isize {
                let source = if i < off { 0 } else { (i - off).div_euclid(a) };
                let source = if closed { source } else { source.min(n - 2) };
                let p = fine.at(i);
                let best = (-1..=1)
                    .map(|shift| {
                        let k = coarse_edge(source + shift);
                        segment_distance_squared(p, coarse.at(k), coarse.at(k + 1))
                    })
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(best);
            }
            for j in starts[s] as isize..starts[s + 1] as isize {
                let centre = j * a + off;
                let p = coarse.at(j);
                let best = (-(a + 1)..=a + 1)
                    .map(|shift| {
                        let k = fine_edge(centre + shift);
                        segment_distance_squared(p, fine.at(k), fine.at(k + 1))
                    })
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(best);
            }
            worst
        })
        .collect()
}

/// Spans per share of a long piece, which threads make side by side.
const SHARE_SPANS: usize = 1024;

/// The pieces with every long one cut into shares of about [`SHARE_SPANS`] spans (each with its own
/// margins), in order. A share's points are the piece's, bit for bit, so the cut changes no result.
fn shares(shape: &Shape, pieces: Vec<Piece>, starts: &[usize]) -> Vec<Piece> {
    if pieces.iter().all(|p| p.s1 - p.s0 < 2 * SHARE_SPANS) {
        return pieces;
    }
    let mut out = Vec::with_capacity(pieces.len());
    for piece in pieces {
        if piece.s1 - piece.s0 < 2 * SHARE_SPANS {
            out.push(piece);
            continue;
        }
        let mut t0 = piece.s0;
        while t0 < piece.s1 {
            let t1 = if piece.s1 - t0 < 2 * SHARE_SPANS { piece.s1 } else { t0 + SHARE_SPANS };
            out.push(piece.part(shape, t0, t1, starts));
            t0 = t1;
        }
    }
    out
}

/// `make` of every piece, in order: side by side on the caller's threads when `parallel`.
fn each<T: Send>(parallel: bool, pieces: &[Piece], make: impl Fn(&Piece) -> T + Sync + Send) -> Vec<T> {
    if parallel && pieces.len() > 1 {
        use rayon::prelude::*;
        pieces.par_iter().map(make).collect()
    } else {
        pieces.iter().map(make).collect()
    }
}

/// Maximal runs of spans in `s0 .. s1` for which `keep` holds.
fn runs(s0: usize, s1: usize, keep: impl Fn(usize) -> bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut s = s0;
    while s < s1 {
        if !keep(s) {
            s += 1;
            continue;
        }
        let t0 = s;
        while s < s1 && keep(s) {
            s += 1;
        }
        out.push((t0, s));
    }
    out
}

/// What [`choose`] needs besides the curve.
pub(crate) struct Ask<'a> {
    pub scheme: &'a Scheme,
    pub tolerance: Option<f64>,
    pub max_segment: Option<f64>,
    pub thin: bool,
    pub ceiling: usize,
    pub max_points: usize,
    /// Whether the pieces of a level may be made side by side by the caller's threads.
    pub parallel: bool,
}

/// The points of a checked curve (`local`: in its `frame`) span by span within `tolerance` of the
/// limit curve and with no edge longer than `max_segment` (either may be absent); `None` when a joint
/// leaves too little of the tolerance or is too long (the caller takes uniform levels).
pub(crate) fn choose(
    points: &[Point],
    local: &[Point],
    frame: Frame,
    topology: Topology,
    ask: &Ask,
) -> Result<Option<Chosen>, Error> {
    let Ask { scheme, tolerance, max_segment, thin, ceiling, max_points, parallel } = *ask;
    let shape = Shape::new(scheme, topology, points.len());
    let spans = shape.spans;
    let mut starts: Vec<usize> = (0..spans).chain([points.len()]).collect();
    let stubs_after = |stubs: usize| if shape.cuts_ends { next_stubs(stubs) } else { 0 };

    // Pass 1: how deep each span goes, and its bound there.
    let mut depth = vec![usize::MAX; spans];
    let mut bounds = vec![0.0f64; spans];
    let mut before = vec![0.0f64; spans];
    let mut unsettled = vec![0usize; spans];
    let mut pieces = vec![first_piece(&shape, local, &starts)];
    let (mut stubs, mut done_points) = (0, 0usize);
    let top = MAX_LEVELS.min(ceiling);
    let goal = tolerance.map_or(f64::INFINITY, |t| t * SPAN_SHARE);
    let longest = max_segment.map_or(f64::INFINITY, |m| m * SEGMENT_SHARE);
    let mut long_left = false;
    for level in 0..=top {
        if pieces.is_empty() {
            break;
        }
        let next = shape.next_starts(&starts).ok_or(Error::Allocation { points: usize::MAX })?;
        let active: usize = pieces.iter().flat_map(|p| p.s0..p.s1).map(|s| next[s + 1] - next[s]).sum();
        let size = done_points.checked_add(active);
        if size.is_none_or(|size| size > max_points) {
            let goal = if long_left || tolerance.is_none() { "max_segment" } else { "tolerance" };
            return Err(Error::GoalOverBudget { goal, level: level + 1, size, budget: max_points });
        }
        long_left = false;
        let pieces_now = if parallel { shares(&shape, pieces, &starts) } else { pieces };
        let measured = each(parallel, &pieces_now, |piece| {
            let fine = advance(&shape, piece, &starts, &next, stubs);
            let squared = span_distances(&shape, piece, &fine, &starts, &next);
            (fine, squared)
        });
        // Each span's distance, for its neighbours: a span takes those of its neighbours still
        // going on at this level (the runs of them, not the shares a run was cut into), and round
        // the wrap too when all of a closed curve's spans go on (a corner at P₀ also bends the last
        // span's points near it).
        let mut squared_of = vec![f64::NAN; spans];
        for (piece, (_, squared)) in pieces_now.iter().zip(&measured) {
            squared_of[piece.s0..piece.s1].copy_from_slice(squared);
        }
        let whole_ring = shape.closed() && squared_of.iter().all(|d| !d.is_nan());
        let near = |s: usize| {
            let mut worst = squared_of[s];
            for t in [s.checked_sub(1), Some(s + 1).filter(|&t| t < spans)].into_iter().flatten() {
                if !squared_of[t].is_nan() {
                    worst = worst.max(squared_of[t]);
                }
            }
            match (whole_ring, s) {
                (true, 0) => worst.max(squared_of[spans - 1]),
                (true, s) if s + 1 == spans => worst.max(squared_of[0]),
                _ => worst,
            }
        };
        let mut deeper = Vec::new();
        for (piece, (fine, _)) in pieces_now.iter().zip(&measured) {
            let (s0, s1) = (piece.s0, piece.s1);
            // A span's own edges at this level, to the first point of the next span.
            let last = starts[spans] as isize - 1;
            let long = |s: usize| {
                let (lo, hi) = (starts[s] as isize, starts[s + 1] as isize);
                (lo..hi)
                    .filter(|&i| shape.closed() || i < last)
                    .any(|i| frame.to_world_length((piece.at(i + 1) - piece.at(i)).length()) > longest)
            };
            for s in s0..s1 {
                let distance = frame.to_world_length(near(s).sqrt());
                let ratio = if before[s] > 0.0 { (distance / before[s]).max(SLOWEST_DECAY) } else { 0.5 };
                let bound = if ratio < UNSETTLED_DECAY { distance / (1.0 - ratio) } else { f64::INFINITY };
                unsettled[s] = if ratio >= UNSETTLED_DECAY && level >= 3 { unsettled[s] + 1 } else { 0 };
                if let Some(tolerance) = tolerance.filter(|_| unsettled[s] >= UNSETTLED_LEVELS && bound > goal) {
                    return Err(Error::NotSettling { tolerance, distance, level, levels: UNSETTLED_LEVELS });
                }
                let too_long = max_segment.is_some() && long(s);
                long_left |= too_long;
                // Without a tolerance the bound decides nothing (on a circle it is rounding's noise).
                let near_enough = tolerance.is_none() || bound <= goal;
                if (near_enough && !too_long) || level == ceiling {
                    depth[s] = level;
                    bounds[s] = bound;
                    done_points += starts[s + 1] - starts[s];
                }
                before[s] = distance;
            }
            for (t0, t1) in runs(s0, s1, |s| depth[s] == usize::MAX) {
                deeper.push(fine.part(&shape, t0, t1, &next));
            }
        }
        pieces = deeper;
        starts = next;
        stubs = stubs_after(stubs);
    }
    if !pieces.is_empty() {
        return Err(Error::TooManyLevels { levels: MAX_LEVELS + 1, max: MAX_LEVELS });
    }

    // Neighbours at most one level apart: a joint then lies within a piece's margins.
    let grade = |depth: &mut [usize]| {
        let rounds = if shape.closed() { 2 } else { 1 };
        for _ in 0..rounds {
            for s in 1..spans {
                depth[s] = depth[s].max(depth[s - 1].saturating_sub(1));
            }
            if shape.closed() {
                depth[0] = depth[0].max(depth[spans - 1].saturating_sub(1));
            }
            for s in (0..spans - 1).rev() {
                depth[s] = depth[s].max(depth[s + 1].saturating_sub(1));
            }
            if shape.closed() {
                depth[spans - 1] = depth[spans - 1].max(depth[0].saturating_sub(1));
            }
        }
    };
    // With a max_segment, a span whose edge to its neighbour's first point (which a finer level
    // moves) is too long goes a level deeper, until no edge is.
    let mut deeper_rounds = 0;
    let (mut curve, taken, reach, bound, size, deepest) = loop {
        grade(&mut depth);
        let deepest = depth.iter().copied().max().unwrap_or(0);
        let (taken, joints) = take(&shape, local, &depth, parallel)?;
        // Each span's bound with the gaps of its joints; a curve whose joints use up the tolerance
        // takes uniform levels.
        let gaps = joint_gaps(&taken, &joints, shape.arity, shape.closed());
        let reach: Vec<f64> = (0..spans).map(|s| bounds[s] + frame.to_world_length(gaps[s].sqrt())).collect();
        if let Some(tolerance) = tolerance {
            if (0..spans).any(|s| gaps[s] > 0.0 && reach[s] > tolerance) {
                return Ok(None);
            }
        }
        let bound = if tolerance.is_some() { reach.iter().copied().fold(0.0, f64::max) } else { 0.0 };

        let size: usize = taken.iter().map(Vec::len).sum();
        let mut curve = Vec::new();
        curve.try_reserve_exact(size).map_err(|_| Error::Allocation { points: size })?;
        for (s, span) in taken.iter().enumerate() {
            if depth[s] == 0 {
                // Level 0 is the caller's own points, exactly.
                let end = if s + 1 == spans { points.len() } else { s + 1 };
                curve.extend_from_slice(&points[s..end]);
            } else {
                curve.extend(span.iter().map(|&q| frame.to_world(q)));
            }
        }
        if topology.keep_ends() {
            let last = curve.len() - 1;
            curve[0] = points[0];
            curve[last] = points[points.len() - 1];
        }
        if frame.rescales() {
            if let Some(index) = curve.iter().position(|p| !p.is_finite()) {
                return Err(Error::OutOfRange { index });
            }
        }
        let long = max_segment.map_or_else(Vec::new, |m| long_joints(&curve, &taken, &depth, topology.is_closed(), m));
        if long.is_empty() {
            break (curve, taken, reach, bound, size, deepest);
        }
        deeper_rounds += 1;
        if deeper_rounds > MAX_LEVELS || long.iter().any(|&s| depth[s] >= ceiling.min(MAX_LEVELS)) {
            return Ok(None); // a ceiling holds an edge too long: uniform levels stop there as well
        }
        for s in long {
            depth[s] += 1;
        }
    };
    if let Some(tolerance) = tolerance.filter(|_| thin && max_segment.is_none() && deepest > 0 && size >= 3) {
        // Each point may move by what its span's bound leaves of the tolerance.
        let slack: Vec<f64> = taken
            .iter()
            .zip(&reach)
            .flat_map(|(span, &r)| std::iter::repeat_n((tolerance - r).max(0.0), span.len()))
            .collect();
        let kept = simplify_within(&curve, &slack, topology.is_closed())?;
        curve = kept.into_iter().map(|i| curve[i]).collect();
    }
    Ok(Some(Chosen { points: curve, level: deepest, bound, size }))
}

/// Each joint of two depths: the span before it, and the finer level's points round it.
type Joints = Vec<(usize, Vec<Point>)>;

/// Pass 2 of [`choose`]: each span's points from its level (`depth`, graded), descending again,
/// and at every joint of two depths the span before it and the finer level's points there.
fn take(shape: &Shape, local: &[Point], depth: &[usize], parallel: bool) -> Result<(Vec<Vec<Point>>, Joints), Error> {
    let spans = shape.spans;
    let deepest = depth.iter().copied().max().unwrap_or(0);
    let mut starts: Vec<usize> = (0..spans).chain([local.len()]).collect();
    let mut taken: Vec<Vec<Point>> = vec![Vec::new(); spans];
    let mut pieces = vec![first_piece(shape, local, &starts)];
    let mut stubs = 0;
    // Each joint of two depths: the span before it, and the finer level's points there.
    let mut joints: Joints = Vec::new();
    for level in 0..=deepest {
        let mut deeper = Vec::new();
        for piece in &pieces {
            for s in piece.s0..piece.s1 {
                if depth[s] != level {
                    continue;
                }
                let (lo, hi) = (starts[s] as isize, starts[s + 1] as isize);
                taken[s] = (lo..hi).map(|i| piece.at(i)).collect();
                let closed = shape.closed();
                let previous = if s > 0 { Some(s - 1) } else { closed.then(|| spans - 1) };
                let following = if s + 1 < spans { Some(s + 1) } else { closed.then_some(0) };
                for (neighbour, at_start) in [(previous, true), (following, false)] {
                    if let Some(c) = neighbour.filter(|&c| level > 0 && depth[c] + 1 == level) {
                        // The finer level's points round the joint, measured once every span is taken.
                        let a = shape.arity as isize;
                        let (left, range) = if at_start { (c, lo - a - 1..=lo + 1) } else { (s, hi - 1..=hi + a + 1) };
                        let clamp = |i: isize| i.clamp(piece.start, piece.end() - 1);
                        let near = (clamp(*range.start())..=clamp(*range.end())).map(|i| piece.at(i)).collect();
                        joints.push((left, near));
                    }
                }
            }
            let parts = runs(piece.s0, piece.s1, |s| depth[s] > level);
            for (t0, t1) in parts {
                let part = piece.part(shape, t0, t1, &starts);
                deeper.push(part);
            }
        }
        if level == deepest {
            break;
        }
        let next = shape.next_starts(&starts).ok_or(Error::Allocation { points: usize::MAX })?;
        let deeper = if parallel { shares(shape, deeper, &starts) } else { deeper };
        pieces = each(parallel, &deeper, |piece| advance(shape, piece, &starts, &next, stubs));
        starts = next;
        stubs = if shape.cuts_ends { next_stubs(stubs) } else { 0 };
    }
    Ok((taken, joints))
}

/// The spans to take a level deeper so that no edge of `curve` (its spans' points `taken`, one after
/// another) is longer than `max_segment`: of each such edge, the shallower span of its two ends and
/// the run of spans as deep round it (the joint would only move along the run, a span at a time).
fn long_joints(curve: &[Point], taken: &[Vec<Point>], depth: &[usize], closed: bool, max_segment: f64) -> Vec<usize> {
    let mut span_of = Vec::with_capacity(curve.len());
    for (s, span) in taken.iter().enumerate() {
        span_of.extend(std::iter::repeat_n(s, span.len()));
    }
    let n = curve.len();
    let edges = if closed { n } else { n.saturating_sub(1) };
    let out: Vec<usize> = (0..edges)
        .filter(|&i| (curve[(i + 1) % n] - curve[i]).length() > max_segment)
        .map(|i| {
            let (s, t) = (span_of[i], span_of[(i + 1) % n]);
            if depth[t] < depth[s] {
                t
            } else {
                s
            }
        })
        .collect();
    let spans = depth.len();
    let mut marked = vec![false; spans];
    for s in out {
        let step = |k: usize, forward: bool| match (forward, closed) {
            (true, _) if k + 1 < spans => Some(k + 1),
            (false, _) if k > 0 => Some(k - 1),
            (true, true) => Some(0),
            (false, true) => Some(spans - 1),
            _ => None,
        };
        marked[s] = true;
        for forward in [true, false] {
            let mut at = s;
            while let Some(k) = step(at, forward).filter(|&k| depth[k] == depth[s] && !marked[k]) {
                marked[k] = true;
                at = k;
            }
        }
    }
    (0..spans).filter(|&s| marked[s]).collect()
}

/// The gap (squared, local frame) of each span's joints: for the joint after span `j` (`joints`: `j`
/// and the finer level's points round it), the larger of the joint's two ends against the finer
/// level's polyline there and each of those points against the output near the joint (`2a + 2`
/// points each side, across spans where a span is short).
fn joint_gaps(taken: &[Vec<Point>], joints: &[(usize, Vec<Point>)], arity: usize, closed: bool) -> Vec<f64> {
    let spans = taken.len();
    let mut gaps = vec![0.0f64; spans];
    if joints.is_empty() {
        return gaps;
    }
    let mut first = Vec::with_capacity(spans + 1);
    let mut total = 0;
    for span in taken {
        first.push(total);
        total += span.len();
    }
    let flat: Vec<Point> = taken.iter().flatten().copied().collect();
    let at = |i: isize| -> Option<Point> {
        if closed {
            Some(flat[i.rem_euclid(total as isize) as usize])
        } else {
            usize::try_from(i).ok().and_then(|i| flat.get(i).copied())
        }
    };
    for (left, near) in joints {
        let right = (left + 1) % spans;
        let joint = first[right] as isize + if right == 0 { total as isize } else { 0 };
        // Far enough each side to reach past the finer points even where the coarser side is sparse.
        let reach = 2 * arity as isize + 2;
        let output: Vec<Point> = (joint - reach..joint + reach).filter_map(at).collect();
        let ends: Vec<Point> = [joint - 1, joint].into_iter().filter_map(at).collect();
        let gap = one_way(&ends, near).max(one_way(near, &output));
        gaps[*left] = gaps[*left].max(gap);
        gaps[right] = gaps[right].max(gap);
    }
    gaps
}

/// The largest squared distance from a vertex of `from` to the polyline `to`.
fn one_way(from: &[Point], to: &[Point]) -> f64 {
    from.iter()
        .map(|&p| match to {
            [only] => (p - *only).length_squared(),
            _ => to.windows(2).map(|w| segment_distance_squared(p, w[0], w[1])).fold(f64::INFINITY, f64::min),
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accuracy::{choose_uniform, Choice, Goal};
    use crate::engine::stepper::Stepper;
    use crate::engine::Options;
    use crate::registry::registry;
    use crate::{subdivide, DEFAULT_MAX_POINTS};

    fn wavy(n: usize, seed: u64) -> Vec<Point> {
        let mut random = crate::testing::Lcg(seed);
        let mut next = || random.unit();
        (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 3.0 + 0.4 * next() + if i % 11 == 0 { 1.5 } else { 0.0 };
                Point::new(5e5 + r * t.cos(), 4e6 + r * t.sin())
            })
            .collect()
    }

    const TOPOLOGIES: [Topology; 3] =
        [Topology::Closed, Topology::Open { keep_ends: true }, Topology::Open { keep_ends: false }];

    /// A piece of any run of spans, carried down level by level, holds the engine's points of each
    /// level there, bit for bit: every point-refining scheme, both kinds of end, runs at the ends
    /// and inside, and the span distances over the whole curve are the curve's level distance.
    #[test]
    fn pieces_hold_the_engines_levels_bit_for_bit() {
        let points = wavy(40, 3);
        for info in registry() {
            let scheme = Scheme::by_name(info.name).unwrap();
            if scheme.carries_normals() {
                continue;
            }
            for topology in TOPOLOGIES {
                let stepper = Stepper::new(&points, &scheme, topology).unwrap();
                let (frame, local) = (stepper.frame(), stepper.current().to_vec());
                let shape = Shape::new(&scheme, topology, points.len());
                let spans = shape.spans;
                for (t0, t1) in [(0, spans), (0, 5), (7, 19), (spans - 4, spans), (3, 4)] {
                    let mut starts: Vec<usize> = (0..spans).chain([points.len()]).collect();
                    let whole = first_piece(&shape, &local, &starts);
                    let mut piece = whole.part(&shape, t0, t1, &starts);
                    let mut stubs = 0;
                    for level in 1..=4 {
                        let next = shape.next_starts(&starts).unwrap();
                        let fine = advance(&shape, &piece, &starts, &next, stubs);
                        let engine = subdivide(&points, &scheme, level, topology, DEFAULT_MAX_POINTS).unwrap();
                        assert_eq!(engine.len(), next[spans], "{} {topology:?}", info.name);
                        let m = engine.len() as isize;
                        for i in fine.start..fine.end() {
                            let mut q = frame.to_world(fine.at(i));
                            let e = engine[i.rem_euclid(m) as usize];
                            if topology.keep_ends() && (i == 0 || i == m - 1) {
                                q = e; // the engine puts the caller's own end points back
                            }
                            assert!(
                                q.x.to_bits() == e.x.to_bits() && q.y.to_bits() == e.y.to_bits(),
                                "{} {topology:?} spans {t0}..{t1} level {level} point {i}: {q:?} vs {e:?}",
                                info.name
                            );
                        }
                        if (t0, t1) == (0, spans) && level == 1 {
                            let squared = span_distances(&shape, &piece, &fine, &starts, &next);
                            let worst = squared.iter().copied().fold(0.0, f64::max);
                            let coarse: Vec<Point> = local.clone();
                            let fine_level: Vec<Point> = (0..next[spans] as isize).map(|i| fine.at(i)).collect();
                            let closed = topology.is_closed();
                            let whole = crate::accuracy::farthest_squared(
                                &coarse,
                                &fine_level,
                                scheme.arity(),
                                closed,
                                shape.off,
                            );
                            assert_eq!(worst.to_bits(), whole.to_bits(), "{} {topology:?}", info.name);
                        }
                        piece = fine;
                        starts = next;
                        stubs = if shape.cuts_ends { next_stubs(stubs) } else { 0 };
                    }
                }
            }
        }
    }

    /// Span by span, the curve stays within the tolerance of a deep uniform level both ways (no
    /// joint leaves too little of it, not even at a corner at P₀ of a closed curve), with about as
    /// many points as uniform levels keep after the same thinning (not lian3 and lian3b,
    /// whose levels do not settle on this curve).
    #[test]
    fn spans_by_tolerance_lie_within_it_of_a_deep_level() {
        for info in registry() {
            let scheme = Scheme::by_name(info.name).unwrap();
            if scheme.carries_normals() || info.name.starts_with("lian3") {
                continue;
            }
            for topology in TOPOLOGIES {
                // A rectangle sampled along its sides, a corner at P₀: straight spans next to sharp
                // ones, and one across the wrap.
                let rectangle: Vec<Point> = (0..40)
                    .map(|i| match i / 10 {
                        0 => Point::new(i as f64 * 0.4, 0.0),
                        1 => Point::new(4.0, (i - 10) as f64 * 0.1),
                        2 => Point::new(4.0 - (i - 20) as f64 * 0.4, 1.0),
                        _ => Point::new(0.0, 1.0 - (i - 30) as f64 * 0.1),
                    })
                    .collect();
                for points in [wavy(64, 11), rectangle] {
                    let tolerance = 1e-2;
                    let stepper = Stepper::new(&points, &scheme, topology).unwrap();
                    let ask = Ask {
                        scheme: &scheme,
                        tolerance: Some(tolerance),
                        max_segment: None,
                        thin: true,
                        ceiling: 30,
                        max_points: DEFAULT_MAX_POINTS,
                        parallel: false,
                    };
                    let Some(chosen) = choose(&points, stepper.current(), stepper.frame(), topology, &ask).unwrap()
                    else {
                        panic!("{} {topology:?} {tolerance}: joints use up the tolerance", info.name);
                    };
                    let deep = subdivide(&points, &scheme, chosen.level + 2, topology, 1 << 26).unwrap();
                    let closed = topology.is_closed();
                    let there = hausdorff_one_way(&chosen.points, &deep, closed);
                    let back = hausdorff_one_way(&deep, &chosen.points, closed);
                    assert!(
                        there <= tolerance && back <= tolerance,
                        "{} {topology:?} T {tolerance}: {there:.3e} / {back:.3e}",
                        info.name
                    );
                    let choice = Choice {
                        scheme: &scheme,
                        goal: Goal { tolerance: Some(tolerance), max_segment: None },
                        thin: true,
                        options: Options { max_points: DEFAULT_MAX_POINTS, ..Options::default() },
                    };
                    let uniform = choose_uniform(&points, topology, 30, false, &choice).unwrap();
                    // Thinning the same tolerance keeps about as many points either way.
                    assert!(
                        chosen.points.len() * 100 <= uniform.points.len() * 105,
                        "{} {topology:?} T {tolerance}: {} points, uniform levels {}",
                        info.name,
                        chosen.points.len(),
                        uniform.points.len()
                    );
                }
            }
        }
    }

    /// With a `max_segment`, each span goes as deep as its own edges need: a ring of short edges
    /// with one long one has no edge longer, and fewer points than one level for the whole ring;
    /// with a tolerance as well, it is also within the tolerance of a deep level both ways.
    #[test]
    fn spans_by_max_segment_go_as_deep_as_their_own_edges_need() {
        let mut points = wavy(64, 5);
        points.truncate(48); // the closing edge is long, the others short
        for name in ["lian4", "chaikin", "dlg4", "quintic"] {
            let scheme = Scheme::by_name(name).unwrap();
            for topology in TOPOLOGIES {
                for tolerance in [None, Some(1e-2)] {
                    let max_segment = 0.2;
                    let stepper = Stepper::new(&points, &scheme, topology).unwrap();
                    let ask = Ask {
                        scheme: &scheme,
                        tolerance,
                        max_segment: Some(max_segment),
                        thin: true,
                        ceiling: 30,
                        max_points: DEFAULT_MAX_POINTS,
                        parallel: false,
                    };
                    let chosen = choose(&points, stepper.current(), stepper.frame(), topology, &ask).unwrap();
                    let chosen = chosen.unwrap_or_else(|| panic!("{name} {topology:?}: a joint is too long"));
                    let closed = topology.is_closed();
                    assert!(crate::accuracy::longest_edge(&chosen.points, closed) <= max_segment, "{name}");
                    let choice = Choice {
                        scheme: &scheme,
                        goal: Goal { tolerance, max_segment: Some(max_segment) },
                        thin: true,
                        options: Options { max_points: DEFAULT_MAX_POINTS, ..Options::default() },
                    };
                    let uniform = choose_uniform(&points, topology, 30, false, &choice).unwrap();
                    assert!(
                        chosen.points.len() < uniform.points.len(),
                        "{name} {topology:?} {tolerance:?}: {} points, uniform levels {}",
                        chosen.points.len(),
                        uniform.points.len()
                    );
                    if let Some(tolerance) = tolerance {
                        let deep = subdivide(&points, &scheme, chosen.level + 2, topology, 1 << 26).unwrap();
                        let there = hausdorff_one_way(&chosen.points, &deep, closed);
                        let back = hausdorff_one_way(&deep, &chosen.points, closed);
                        assert!(
                            there <= tolerance && back <= tolerance,
                            "{name} {topology:?}: {there:.3e} / {back:.3e}"
                        );
                    } else {
                        assert_eq!(chosen.bound, 0.0);
                    }
                }
            }
        }
    }

    /// A long curve's pieces cut into shares and made side by side give the points made in one
    /// piece, bit for bit: by tolerance and by `max_segment`, closed and open.
    #[test]
    fn shares_made_side_by_side_change_nothing() {
        let n = 3 * SHARE_SPANS + 77;
        let points: Vec<Point> = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 3.0 + 0.2 * (5.0 * t).sin() + if i % 97 == 0 { 0.05 } else { 0.0 };
                Point::new(r * t.cos(), r * t.sin())
            })
            .collect();
        let scheme = Scheme::by_name("lian4").unwrap();
        for topology in TOPOLOGIES {
            for (tolerance, max_segment) in [(Some(1e-5), None), (None, Some(2e-3)), (Some(1e-4), Some(5e-3))] {
                let stepper = Stepper::new(&points, &scheme, topology).unwrap();
                let run = |parallel| {
                    let ask = Ask {
                        scheme: &scheme,
                        tolerance,
                        max_segment,
                        thin: true,
                        ceiling: 30,
                        max_points: DEFAULT_MAX_POINTS,
                        parallel,
                    };
                    let chosen = choose(&points, stepper.current(), stepper.frame(), topology, &ask).unwrap();
                    chosen.unwrap_or_else(|| panic!("{topology:?} {tolerance:?} {max_segment:?}: uniform levels"))
                };
                let (alone, side_by_side) = (run(false), run(true));
                assert_eq!(alone.level, side_by_side.level, "{topology:?} {tolerance:?} {max_segment:?}");
                assert_eq!(alone.bound.to_bits(), side_by_side.bound.to_bits());
                assert!(alone
                    .points
                    .iter()
                    .zip(&side_by_side.points)
                    .all(|(a, b)| a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits()));
                assert_eq!(alone.points.len(), side_by_side.points.len());
            }
        }
    }

    /// The largest distance from a vertex of `a` to the polyline `b` (brute force).
    fn hausdorff_one_way(a: &[Point], b: &[Point], closed: bool) -> f64 {
        let mut edges: Vec<(Point, Point)> = b.windows(2).map(|w| (w[0], w[1])).collect();
        if closed {
            edges.push((b[b.len() - 1], b[0]));
        }
        a.iter()
            .map(|&p| edges.iter().map(|&(u, v)| segment_distance_squared(p, u, v)).fold(f64::INFINITY, f64::min))
            .fold(0.0, f64::max)
            .sqrt()
    }
}
