//! The level loop of one checked curve: every level in the curve's local frame between the two
//! scratch buffers, the last one mapped back as it is stored into the caller's output.

use crate::error::Error;
use crate::frame::Frame;
use crate::kernel::buffers::{try_with_capacity, Scratch};
use crate::kernel::store::should_stream;
use crate::kernel::threads::for_edges;
use crate::rules::{Level, Stubs};
use crate::{fill_padding, Point, Scheme, Topology};

/// One checked curve and how it runs: its points, the scheme, the sizes of levels `0 ..= L`
/// (from [`super::level_sizes`], at least one level), its topology, its frame ([`Frame::around`]
/// the points) and whether threads may share its levels.
pub(crate) struct Job<'a> {
    pub points: &'a [Point],
    pub scheme: &'a Scheme,
    pub sizes: &'a [usize],
    pub topology: Topology,
    pub frame: Frame,
    pub parallel: bool,
    pub progress: Option<Progress<'a>>,
}

/// Told `(levels done, levels)` after each level of a call; answers whether to go on (false: the
/// call stops with [`Error::Interrupted`]).
pub type Progress<'a> = &'a (dyn Fn(usize, usize) -> bool + Sync);

impl Job<'_> {
    fn levels(&self) -> usize {
        self.sizes.len() - 1
    }

    /// Whether the first level reads the caller's points where they are: a linear rule, in their
    /// own frame, on a curve long enough for the copy to matter (a batch's small curves copy into
    /// buffers they reuse), whose levels are not fused (which read a copy).
    fn reads_points_directly(&self) -> bool {
        const DIRECT_MIN_POINTS: usize = 4096;
        self.scheme.is_linear()
            && self.frame == Frame::IDENTITY
            && self.points.len() >= DIRECT_MIN_POINTS
            && !self.fuses()
    }

    /// Whether every level runs a block of the output at a time ([`refine_fused`]): no level but the
    /// input's copy is ever held whole, so a large call's memory is its output and its input, and the
    /// levels between stay in the caches. Closed curves of at least two levels with a large output.
    fn fuses(&self) -> bool {
        let levels = self.levels();
        self.topology.is_closed() && levels >= 2 && self.sizes[levels] >= FUSED_MIN_POINTS
    }
}

/// Outputs from this many points run their levels fused: below it every level fits in the caches anyway.
const FUSED_MIN_POINTS: usize = 1 << 18;

/// Edges of the level before last per block of [`refine_fused`] (measured with `make bench`): the block's points of that level
/// (16 bytes each), and the fewer of each level under it, stay in the second-level cache until read.
const FUSED_BLOCK: usize = 32768;

/// Runs `job` into `out` (exactly the last level long), with the batch's `scratch` or, for a single
/// curve, buffers of its own.
pub(crate) fn run(job: Job, out: &mut [Point], scratch: Option<&mut Scratch>) -> Result<(), Error> {
    // Linear rules take no decisions: they need a frame only to keep coordinates near the ends of the
    // float64 range inside it.
    let frame = if job.scheme.is_linear() && job.frame.is_moderate() { Frame::IDENTITY } else { job.frame };
    let job = Job { frame, ..job };
    if let Some(rule) = job.scheme.pair_rule() {
        super::pairs::run(&job, rule, out)?;
        return finish(&job, out);
    }
    match scratch {
        Some(scratch) => refine_levels(&job, out, scratch)?,
        None => {
            // Levels that the buffers hold: all but the last, less the caller's own points when a
            // linear rule reads them directly.
            let levels = job.levels();
            let direct = job.reads_points_directly();
            // Fused, only the input's copy is held.
            let top = if job.fuses() { 0 } else { levels - 1 };
            let held = if direct { &job.sizes[1..=top] } else { &job.sizes[..=top] };
            // A lone framed copy of the input is built as it is copied, not zeroed first.
            let mut fresh = match held.iter().copied().max() {
                Some(largest) if direct || held.len() > 1 => {
                    Scratch::fresh(job.scheme.padding().total().saturating_add(largest), held.len())?
                }
                _ => Scratch::default(),
            };
            refine_levels(&job, out, &mut fresh)?;
        }
    }
    finish(&job, out)
}

/// Every level between the two scratch buffers, the last one mapped back as it is stored into
/// `out`. A linear rule's first level reads the points where they are instead of a framed copy.
fn refine_levels(job: &Job, out: &mut [Point], scratch: &mut Scratch) -> Result<(), Error> {
    let Job { points, scheme, sizes, topology, frame, parallel, progress } = *job;
    let report = |done: usize| match progress {
        Some(progress) if !progress(done, sizes.len() - 1) => Err(Error::Interrupted { levels: done }),
        _ => Ok(()),
    };
    let levels = job.levels();
    let fused = !scratch.reuse && job.fuses();
    let (pad, phantom) = (scheme.padding(), scheme.phantom());
    let largest_input = sizes[..levels].iter().copied().max().unwrap_or(0);
    if scratch.reuse {
        scratch.ensure(pad.total() + largest_input)?;
    }
    let last = levels - 1;
    // Streamed when large: the caller's new array is read by nobody here (not for a batch's small
    // curves: see kernel/store.rs).
    let stream_out = !scratch.reuse && should_stream(out);
    let mut first = 0;
    match scheme.linear_rule() {
        // A linear rule's first level reads the caller's points as they are: no frame, no copy.
        Some(rule) if job.reads_points_directly() => {
            if levels == 1 {
                rule.refine_points(points, topology, phantom, parallel, stream_out, out);
                return report(1);
            }
            let m = sizes[1];
            rule.refine_points(
                points,
                topology,
                phantom,
                parallel,
                false,
                &mut scratch.ext[pad.before..pad.before + m],
            );
            fill_padding(&mut scratch.ext[..pad.total() + m], m, pad, topology, phantom);
            first = 1;
            report(1)?;
        }
        _ => {
            let len = pad.total() + points.len();
            if scratch.ext.len() < len {
                let mut framed = try_with_capacity(len)?;
                framed.resize(pad.before, Point::ZERO);
                framed.extend(points.iter().map(|&p| frame.to_local(p)));
                framed.resize(len, Point::ZERO);
                scratch.ext = framed;
            } else {
                for (slot, &p) in scratch.ext[pad.before..].iter_mut().zip(points) {
                    *slot = frame.to_local(p);
                }
            }
            fill_padding(&mut scratch.ext[..len], points.len(), pad, topology, phantom);
        }
    }
    // The straight runs at kept ends that the rules cut on (none in the caller's own points).
    let cuts_ends = topology.keep_ends() && scheme.vertex_slots() == 0 && !scheme.is_linear();
    let mut stubs = 0;
    let held_last = if fused { first } else { last };
    for done in first..held_last {
        let (n, m) = (sizes[done], sizes[done + 1]);
        let output = &mut scratch.spare[..pad.total() + m];
        let input = &scratch.ext[..pad.total() + n];
        // Kept in the cache: the next level reads it at once.
        let level = Level {
            ext: input,
            n,
            topology,
            frame: Frame::IDENTITY,
            parallel,
            stubs: Stubs::both(stubs),
            stream: false,
        };
        scheme.refine(&level, &mut output[pad.before..pad.before + m]);
        fill_padding(output, m, pad, topology, phantom);
        std::mem::swap(&mut scratch.ext, &mut scratch.spare);
        stubs = if cuts_ends { next_stubs(stubs) } else { 0 };
        report(done + 1)?;
    }
    if !scratch.reuse {
        scratch.spare = Vec::new(); // the level before last is not read by the last: free it before `out` fills
    }
    if fused {
        let n = sizes[first];
        let ext = &scratch.ext[..pad.total() + n];
        let fused = Fused { scheme, ext, n, levels: levels - first, frame };
        return refine_fused(&fused, parallel, stream_out, out, &|k| report(first + k));
    }
    let n = sizes[last];
    let ext = &scratch.ext[..pad.total() + n];
    scheme.refine(&Level { ext, n, topology, frame, parallel, stubs: Stubs::both(stubs), stream: stream_out }, out);
    report(levels)
}

/// Levels run fused over a closed curve ([`refine_fused`]): the scheme, the padded level they start
/// from (`n` points, in the local frame), how many, and the frame the last is mapped out of.
#[derive(Clone, Copy)]
struct Fused<'a> {
    scheme: &'a Scheme,
    ext: &'a [Point],
    n: usize,
    levels: usize,
    frame: Frame,
}

/// `fused.levels` levels of a closed curve from `fused.ext`, the padded level before them (`n` points, in the
/// local frame), a block of [`FUSED_BLOCK`] edges of the level before last at a time: each block's
/// points of every level are made from the few edges of the level under it that they need
/// ([`level_points`]), and its last-level points go straight into `out`, mapped out of `frame`. Every
/// point is the same arithmetic on the same inputs as level by level, so the result is the same bit
/// for bit; the few edges a block's neighbours also need are computed by both. The output is made in
/// `fused` equal shares, each split across threads, and `report(k)` told after the k-th, as if it
/// were a level.
fn refine_fused(
    fused: &Fused,
    parallel: bool,
    stream: bool,
    out: &mut [Point],
    report: &dyn Fn(usize) -> Result<(), Error>,
) -> Result<(), Error> {
    let Fused { scheme, ext, n, levels: fused, frame } = *fused;
    let a = scheme.arity();
    let before_last = a.pow(fused as u32 - 1) * n; // a closed level has `arity` points per edge
    let mut done = 0;
    for share in 1..=fused {
        let end = before_last * share / fused;
        let offset = done;
        for_edges(end - done, a, &mut out[done * a..end * a], parallel, stream, |start, end, part| {
            let (start, end) = (offset + start, offset + end);
            // One buffer per level below the last, reused from block to block.
            let mut buffers: Vec<Vec<Point>> = vec![Vec::new(); fused];
            let mut j0 = start;
            while j0 < end {
                let j1 = (j0 + FUSED_BLOCK).min(end);
                let (points, first) = level_points(scheme, ext, n, fused - 1, j0 as isize, j1 as isize, &mut buffers);
                let target = &mut part[(j0 - start) * a..(j1 - start) * a];
                scheme.refine_inside(points, first..first + (j1 - j0), frame, stream, target);
                j0 = j1;
            }
        });
        done = end;
        report(share)?;
    }
    Ok(())
}

/// The points that edges `k0 .. k1` (unwrapped: below 0 and from the level's size on they wrap) of
/// level `depth` above `ext` read, in `buffers[depth]`, and where edge `k0`'s window starts in them.
/// Level 0 is `ext` itself; a level above it is made from the edges of the one below that it needs.
fn level_points<'b>(
    scheme: &Scheme,
    ext: &'b [Point],
    n: usize,
    depth: usize,
    k0: isize,
    k1: isize,
    buffers: &'b mut [Vec<Point>],
) -> (&'b [Point], usize) {
    let pad = scheme.padding();
    let ai = scheme.arity() as isize;
    // An edge reads its first point's `before` predecessors and at most `after + 1` successors.
    let (before, reach) = (pad.before as isize, (pad.after + 2) as isize);
    let (lower, rest) = buffers.split_at_mut(depth);
    let own = &mut rest[0];
    if depth == 0 {
        let (lo, hi) = (k0 - before, k1 + reach);
        if lo >= 0 && hi as usize <= ext.len() - pad.before {
            // Inside: `ext` as it is (its edge k reads from ext[k]).
            return (ext, k0 as usize);
        }
        // At the wrap: a copy of the neighbourhood, P_i at ext[before + i (mod n)].
        own.clear();
        own.extend((lo..hi).map(|i| ext[pad.before + i.rem_euclid(n as isize) as usize]));
        return (own, 0);
    }
    // Points lo .. hi of this level come from the unwrapped edges q0 .. q1 of the one below.
    let (lo, hi) = (k0 - before, k1 + reach);
    let (q0, q1) = (lo.div_euclid(ai), (hi + ai - 1).div_euclid(ai));
    own.clear();
    own.resize(((q1 - q0) * ai) as usize, Point::ZERO);
    let (points, first) = level_points(scheme, ext, n, depth - 1, q0, q1, lower);
    scheme.refine_inside(points, first..first + (q1 - q0) as usize, Frame::IDENTITY, false, own);
    (own, (lo - q0 * ai) as usize)
}

/// The kept ends exactly as given, and a check that mapping back stayed in range.
fn finish(job: &Job, out: &mut [Point]) -> Result<(), Error> {
    let points = job.points;
    if job.topology.keep_ends() {
        // Mapping back to the frame rounds: the kept ends are the input's own points.
        let last = out.len() - 1;
        out[0] = points[0];
        out[last] = points[points.len() - 1];
    }
    if job.frame.rescales() {
        if let Some(index) = out.iter().position(|p| !p.is_finite()) {
            return Err(Error::OutOfRange { index });
        }
    }
    Ok(())
}

/// The stub length of the next level: a rule that cuts on the edges keeps the cuts of a straight run
/// on it, so the first level makes a run of 2 points after the kept end and every further one doubles it.
pub(crate) fn next_stubs(stubs: usize) -> usize {
    if stubs == 0 {
        2
    } else {
        stubs.saturating_mul(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry::registry;

    fn polygon(n: usize, seed: u64) -> Vec<Point> {
        let mut random = crate::testing::Lcg(seed);
        let mut next = || random.unit();
        (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * (i as f64 + 0.4 * next()) / n as f64;
                let r = 3.0 + next() - if i % 7 == 3 { 1.5 } else { 0.0 }; // some concave corners
                Point::new(r * t.cos() + 10.0, r * t.sin() - 4.0)
            })
            .collect()
    }

    /// Levels fused a block at a time equal them one after the other, bit for bit: every built-in
    /// scheme that refines points, 2 to 4 levels, on polygons from 3 points (every block wraps) to
    /// several blocks, with a frame to map out of, on one thread and on several.
    #[test]
    fn fused_levels_equal_them_one_by_one() {
        for info in registry() {
            let scheme = Scheme::by_name(info.name).unwrap();
            if scheme.pair_rule().is_some() {
                continue;
            }
            let (pad, a) = (scheme.padding(), scheme.arity());
            for (n, seed, most) in [(3, 1, 4), (4, 2, 4), (5, 3, 3), (37, 4, 3), (2500, 5, 3), (20000, 6, 2)] {
                let points = polygon(n, seed);
                let frame = Frame::around(&points);
                let padded = |level: &[Point]| {
                    let mut ext = vec![Point::ZERO; pad.total() + level.len()];
                    ext[pad.before..pad.before + level.len()].copy_from_slice(level);
                    fill_padding(&mut ext, level.len(), pad, Topology::Closed, scheme.phantom());
                    ext
                };
                let local: Vec<Point> = points.iter().map(|&p| frame.to_local(p)).collect();
                let ext = padded(&local);
                let mut level = local.clone();
                for fused in 1..=most {
                    let input = padded(&level);
                    let mut next = vec![Point::ZERO; a * level.len()];
                    let last = fused == most;
                    let mapped = if last { frame } else { Frame::IDENTITY };
                    let step = Level {
                        ext: &input,
                        n: level.len(),
                        topology: Topology::Closed,
                        frame: mapped,
                        parallel: false,
                        stubs: Stubs::NONE,
                        stream: false,
                    };
                    scheme.refine(&step, &mut next);
                    level = next;
                }
                for parallel in [false, true] {
                    let mut out = vec![Point::ZERO; level.len()];
                    let reported = std::sync::Mutex::new(Vec::new());
                    let report = |k: usize| {
                        reported.lock().unwrap().push(k);
                        Ok(())
                    };
                    crate::kernel::threads::Threads::Fixed(2)
                        .install(|_| {
                            let fused = Fused { scheme: &scheme, ext: &ext, n, levels: most, frame };
                            refine_fused(&fused, parallel, false, &mut out, &report)
                        })
                        .unwrap();
                    assert_eq!(reported.into_inner().unwrap(), (1..=most).collect::<Vec<_>>());
                    let same = out
                        .iter()
                        .zip(&level)
                        .all(|(a, b)| a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits());
                    assert!(same, "{} on {n} points, {most} levels (parallel: {parallel})", info.name);
                }
            }
        }
    }
}
