//! One level of the Lane–Riesenfeld algorithm on point-normal pairs, with circle averages
//! (docs/schemes.md §6): the level step every point-normal scheme shares, and [`PairRule`], what such
//! a scheme adds (its first pairs).
//!
//! From pairs `Q_0 … Q_{N−1}`: refine (`Q_j`, then the average of `Q_j` and `Q_{j+1}`), then `m − 1`
//! times replace every pair by the average of it and the next. Output `j` is a function of refined
//! pairs `j … j + m − 1` only, so a level is computed in chunks of outputs, each from its own window of
//! the refined sequence in a small buffer that stays in the first-level cache; every output goes through
//! the same averages whatever the chunking, so threads change nothing, bit for bit.
//!
//! Open polygons: the refined sequence has `2N − 1` pairs and does not wrap, so a level has `2N − m`
//! pairs; with kept ends the first and last pairs are put back around them (`2N − m + 2`), so the ends
//! are exact at every level, and pairs of one circle stay on it.

use rayon::prelude::*;

use super::circle_average::{circle_average, Pair};
use crate::kernel::threads::PARALLEL_MIN_POINTS;
use crate::kernel::with_widest_vectors;
use crate::thresholds::HAIRPIN;
use crate::{Point, Topology};

/// The largest degree a scheme may have (docs/schemes.md: 2 … 7).
pub(crate) const MAX_DEGREE: usize = 7;

/// Outputs per chunk: its three windows of `CHUNK + m` pairs (32 bytes each) fit the first-level cache.
const CHUNK: usize = 256;

/// What a point-normal scheme adds to the shared level step: where its levels start.
pub(crate) trait PairRule: Send + Sync {
    /// `m`, 2 … 7: the uniform B-spline degree the scheme has with linear averages.
    fn degree(&self) -> usize;

    /// How many pairs the levels start from, for a polygon of `n` points.
    fn initial_len(&self, n: usize, topology: Topology) -> usize;

    /// The fewest points a polygon needs, so that every level has at least as many pairs as the one
    /// before (at least the topology's own minimum).
    fn min_points(&self, topology: Topology) -> usize;

    /// The first pairs, exactly `initial_len(n)` of them, from the padded polygon (`ext[i + 1] = P_i`
    /// for `i` in `−1 ..= n`, wrapped or with mirror phantoms), in its frame.
    fn initial(&self, ext: &[Point], n: usize, topology: Topology, out: &mut [Pair]);
}

/// Pairs one level makes from `n` (0 for too few, which [`PairRule::min_points`] rules out).
pub(crate) fn step_len(degree: usize, n: usize, topology: Topology) -> Option<usize> {
    let refined = n.checked_mul(2)?;
    match topology {
        Topology::Closed => Some(refined),
        Topology::Open { keep_ends } => {
            let inner = refined.saturating_sub(degree);
            if keep_ends {
                inner.checked_add(2)
            } else {
                Some(inner)
            }
        }
    }
}

/// A chunk's pairs as four arrays (structure of arrays), so that an averaging pass is a loop of
/// independent lanes that the compiler turns into vector instructions.
#[derive(Clone, Copy)]
struct Lanes {
    px: [f64; WINDOW],
    py: [f64; WINDOW],
    nx: [f64; WINDOW],
    ny: [f64; WINDOW],
}

/// Pairs a chunk's window holds: its outputs and the `m − 1` beyond them, and one more for the average
/// of the last refined pair with the next.
const WINDOW: usize = CHUNK + MAX_DEGREE;

impl Lanes {
    const ZERO: Lanes = Lanes { px: [0.0; WINDOW], py: [0.0; WINDOW], nx: [0.0; WINDOW], ny: [0.0; WINDOW] };

    #[inline]
    fn get(&self, j: usize) -> Pair {
        Pair::new(Point::new(self.px[j], self.py[j]), Point::new(self.nx[j], self.ny[j]))
    }

    #[inline]
    fn set(&mut self, j: usize, q: Pair) {
        (self.px[j], self.py[j], self.nx[j], self.ny[j]) = (q.p.x, q.p.y, q.n.x, q.n.y);
    }
}

with_widest_vectors! {
    /// `to[j] = circle_average(from[j], from[j + 1])` for `j < count`, the same operations in the same
    /// order as [`circle_average`] (so the same bits), without its hairpin branch: returns how many
    /// lanes were hairpins, which [`mend_hairpins`] then recomputes.
    fn average_pass(from: &Lanes, to: &mut Lanes, count: usize) -> usize {
        let count = count.min(WINDOW - 1);
        let (ax, bx, ay, by) = (&from.px[..count], &from.px[1..=count], &from.py[..count], &from.py[1..=count]);
        let (anx, bnx, any, bny) = (&from.nx[..count], &from.nx[1..=count], &from.ny[..count], &from.ny[1..=count]);
        let (ox, oy, onx, ony) = (&mut to.px[..count], &mut to.py[..count], &mut to.nx[..count], &mut to.ny[..count]);
        let mut hairpins = 0;
        for j in 0..count {
            let (sx, sy) = (anx[j] + bnx[j], any[j] + bny[j]);
            let length = (sx * sx + sy * sy).sqrt();
            hairpins += usize::from(length <= HAIRPIN);
            let denominator = length + 0.5 * (sx * sx + sy * sy);
            let reciprocal = 1.0 / (length * denominator);
            let inverse = denominator * reciprocal;
            let (nx, ny) = (sx * inverse, sy * inverse);
            let tan_quarter = (anx[j] * sy - any[j] * sx) * (length * reciprocal);
            let (dx, dy) = (bx[j] - ax[j], by[j] - ay[j]);
            let k = 0.5 * tan_quarter;
            ox[j] = (ax[j] + dx * 0.5) + dy * k;
            oy[j] = (ay[j] + dy * 0.5) + -dx * k;
            (onx[j], ony[j]) = (nx, ny);
        }
        hairpins
    }
}

/// Recomputes the hairpin lanes of an [`average_pass`] with [`circle_average`]'s fallback.
#[cold]
fn mend_hairpins(from: &Lanes, to: &mut Lanes, count: usize) {
    for j in 0..count {
        let (sx, sy) = (from.nx[j] + from.nx[j + 1], from.ny[j] + from.ny[j + 1]);
        if (sx * sx + sy * sy).sqrt() <= HAIRPIN {
            to.set(j, circle_average(&from.get(j), &from.get(j + 1)));
        }
    }
}

fn averages(from: &Lanes, to: &mut Lanes, count: usize) {
    if average_pass(from, to, count) > 0 {
        mend_hairpins(from, to, count);
    }
}

/// Where a level's pairs come from: a stored level, or the level one step from a stored one, each of
/// its pairs computed where it is needed. The last two levels of a call are made the second way, so
/// the largest level but one is never stored: no memory to fill for it, and no pass over it.
#[derive(Clone, Copy)]
pub(crate) enum Source<'a> {
    Stored(&'a [Pair]),
    /// The level [`level`] would make from these pairs, `len` ([`step_len`]) long.
    Next {
        input: &'a [Pair],
        len: usize,
    },
}

impl Source<'_> {
    fn first(&self) -> Pair {
        match *self {
            Source::Stored(pairs) | Source::Next { input: pairs, .. } => pairs[0],
        }
    }

    fn last(&self) -> Pair {
        match *self {
            Source::Stored(pairs) | Source::Next { input: pairs, .. } => pairs[pairs.len() - 1],
        }
    }
}

/// The windows a chunk works in (the loaded pairs, and the two its passes alternate between), made once
/// per thread and level, not per chunk; and those of the chunks that make a [`Source::Next`]'s pairs.
struct Scratch {
    outer: [Lanes; 3],
    inner: [Lanes; 3],
    part: [Pair; CHUNK],
}

impl Scratch {
    fn boxed() -> Box<Scratch> {
        Box::new(Scratch { outer: [Lanes::ZERO; 3], inner: [Lanes::ZERO; 3], part: [Pair::default(); CHUNK] })
    }
}

/// Pair `first + k` of a level of `n` pairs: indices wrap when closed; past the end of an open level,
/// its last pair (which no output then uses).
#[inline]
fn index(topology: Topology, n: usize, first: usize, k: usize) -> usize {
    let i = first + k;
    match (topology.is_closed(), i < n) {
        (_, true) => i,
        (true, false) => i % n,
        (false, false) => n - 1,
    }
}

/// What every chunk of a level shares: the degree and the topology.
#[derive(Clone, Copy)]
struct Step {
    degree: usize,
    topology: Topology,
}

/// Outputs `start .. start + out.len()` (at most [`CHUNK`]) of the level made from the stored pairs
/// `input`, not counting kept ends, mapped by `map`.
fn chunk<T>(
    input: &[Pair],
    Step { degree, topology }: Step,
    start: usize,
    out: &mut [T],
    map: &impl Fn(&Pair) -> T,
    lanes: &mut [Lanes; 3],
) {
    let (base, loads) = window(start, out.len(), degree);
    let [q, a, b] = lanes;
    if let Some(run) = input.get(base..base + loads) {
        for (k, pair) in run.iter().enumerate() {
            q.set(k, *pair);
        }
    } else {
        for k in 0..loads {
            q.set(k, input[index(topology, input.len(), base, k)]);
        }
    }
    averages_of_window(start, out, map, degree, [q, a, b]);
}

/// [`chunk`] of the level made from a [`Source::Next`]: its pairs are made, a run of consecutive ones
/// at a time, by chunks of the stored level; kept ends are the stored level's.
fn chunk_of_next<T>(
    input: &[Pair],
    len: usize,
    step: Step,
    start: usize,
    out: &mut [T],
    map: &impl Fn(&Pair) -> T,
    scratch: &mut Scratch,
) {
    let Step { degree, topology } = step;
    let (base, loads) = window(start, out.len(), degree);
    let Scratch { outer, inner, part } = scratch;
    let [q, a, b] = outer;
    let keep = usize::from(topology.keep_ends());
    let mut k = 0;
    while k < loads {
        let i = index(topology, len, base, k);
        if keep == 1 && (i == 0 || i == len - 1) {
            q.set(k, if i == 0 { input[0] } else { input[input.len() - 1] });
            k += 1;
            continue;
        }
        let run = (loads - k).min(len - keep - i).min(CHUNK);
        chunk(input, step, i - keep, &mut part[..run], &|p: &Pair| *p, inner);
        for (j, pair) in part[..run].iter().enumerate() {
            q.set(k + j, *pair);
        }
        k += run;
    }
    averages_of_window(start, out, map, degree, [q, a, b]);
}

/// Refined position `r` is `Q_{r/2}` (even `r`) or the average of `Q_{r/2}` and the next (odd `r`):
/// outputs `start …` need the pairs `Q_{base}` … `Q_{base + loads − 1}`.
#[inline]
fn window(start: usize, outputs: usize, degree: usize) -> (usize, usize) {
    let len = outputs + degree - 1;
    let base = start / 2;
    (base, (start + len - 1) / 2 - base + 2)
}

/// The rest of a chunk, once `q` holds its pairs ([`window`]): refine, the `m − 1` passes, the outputs.
fn averages_of_window<T>(
    start: usize,
    out: &mut [T],
    map: &impl Fn(&Pair) -> T,
    degree: usize,
    [q, a, b]: [&mut Lanes; 3],
) {
    let (base, loads) = window(start, out.len(), degree);
    let len = out.len() + degree - 1;
    averages(q, a, loads - 1);
    // Refined positions alternate: pairs of q at even r, their averages (a) at odd r.
    let odd_start = start % 2;
    for (u, i) in (odd_start..len).step_by(2).enumerate() {
        b.set(i, q.get((start + odd_start) / 2 - base + u));
    }
    for (u, i) in (1 - odd_start..len).step_by(2).enumerate() {
        b.set(i, a.get((start + 1 - odd_start) / 2 - base + u));
    }
    let (mut from, mut to) = (b, a);
    for pass in 0..degree - 1 {
        averages(from, to, len - pass - 1);
        std::mem::swap(&mut from, &mut to);
    }
    for (j, o) in out.iter_mut().enumerate() {
        *o = map(&from.get(j));
    }
}

/// One level from `source` into `out` (exactly [`step_len`] of the source long), each pair mapped by
/// `map` as it is stored (the last level keeps only its points, in the caller's frame).
pub(crate) fn level<T: Send>(
    source: Source,
    degree: usize,
    topology: Topology,
    parallel: bool,
    out: &mut [T],
    map: impl Fn(&Pair) -> T + Sync,
) {
    let inner = if topology.keep_ends() {
        let last = out.len() - 1;
        out[0] = map(&source.first());
        out[last] = map(&source.last());
        &mut out[1..last]
    } else {
        out
    };
    let step = Step { degree, topology };
    let run = |scratch: &mut Box<Scratch>, (c, part): (usize, &mut [T])| match source {
        Source::Stored(input) => chunk(input, step, c * CHUNK, part, &map, &mut scratch.outer),
        Source::Next { input, len } => chunk_of_next(input, len, step, c * CHUNK, part, &map, scratch),
    };
    if parallel && inner.len() >= PARALLEL_MIN_POINTS && rayon::current_num_threads() > 1 {
        inner.par_chunks_mut(CHUNK).enumerate().for_each_init(Scratch::boxed, run);
    } else {
        let mut scratch = Scratch::boxed();
        inner.chunks_mut(CHUNK).enumerate().for_each(|job| run(&mut scratch, job));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn linear_pairs(points: &[(f64, f64)]) -> Vec<Pair> {
        // One normal for all: every circle average is the linear average.
        points.iter().map(|&(x, y)| Pair::new(Point::new(x, y), Point::new(0.0, 1.0))).collect()
    }

    fn run(input: &[Pair], degree: usize, topology: Topology) -> Vec<Point> {
        let mut out = vec![Point::ZERO; step_len(degree, input.len(), topology).unwrap()];
        level(Source::Stored(input), degree, topology, false, &mut out, |q| q.p);
        out
    }

    #[test]
    fn with_linear_averages_degree_2_is_chaikin_and_degree_3_the_cubic_b_spline() {
        let square = linear_pairs(&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)]);
        let chaikin = run(&square, 2, Topology::Closed);
        assert_eq!(
            &chaikin[..4],
            &[Point::new(1.0, 0.0), Point::new(3.0, 0.0), Point::new(4.0, 1.0), Point::new(4.0, 3.0)]
        );
        let cubic = run(&square, 3, Topology::Closed);
        // Edge midpoint of E₀, then the vertex point of P₁: (P₀ + 6P₁ + P₂)/8.
        assert_eq!(&cubic[..2], &[Point::new(2.0, 0.0), Point::new(3.5, 0.5)]);
    }

    #[test]
    fn open_levels_keep_their_ends_and_have_the_documented_length() {
        let line = linear_pairs(&[(0.0, 0.0), (1.0, 0.0), (2.0, 1.0), (4.0, 1.0)]);
        for degree in 2..=MAX_DEGREE {
            let kept = run(&line, degree, Topology::Open { keep_ends: true });
            assert_eq!(kept.len(), 2 * 4 - degree + 2);
            assert_eq!((kept[0], kept[kept.len() - 1]), (line[0].p, line[3].p));
            assert_eq!(run(&line, degree, Topology::Open { keep_ends: false }).len(), 8 - degree);
        }
    }

    #[test]
    fn chunks_and_threads_change_nothing() {
        let n = 3000;
        let input: Vec<Pair> = (0..n)
            .map(|i| {
                let a = i as f64 * 0.37;
                Pair::new(Point::new(a.cos() * (1.0 + 0.1 * a.sin()), a.sin()), Point::new(a.cos(), a.sin()))
            })
            .collect();
        for degree in [2, 3, 7] {
            let mut one = vec![Point::ZERO; 2 * n];
            level(Source::Stored(&input), degree, Topology::Closed, false, &mut one, |q| q.p);
            // Every output from a window of its own, one at a time.
            let mut scratch = Scratch::boxed();
            for (j, p) in one.iter().enumerate() {
                let mut single = [Point::ZERO];
                let step = Step { degree, topology: Topology::Closed };
                chunk(&input, step, j, &mut single, &|q: &Pair| q.p, &mut scratch.outer);
                assert_eq!(single[0], *p, "degree {degree}, output {j}");
            }
        }
    }
}
