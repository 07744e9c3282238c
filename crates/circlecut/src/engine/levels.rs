//! The level loop of one checked curve: every level in the curve's local frame between the two
//! scratch buffers, the last one mapped back as it is stored into the caller's output.

use super::buffers::{try_with_capacity, Scratch};
use crate::error::Error;
use crate::frame::Frame;
use crate::kernel::store::should_stream;
use crate::rules::Level;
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
    /// buffers they reuse).
    fn reads_points_directly(&self) -> bool {
        const DIRECT_MIN_POINTS: usize = 4096;
        self.scheme.is_linear() && self.frame == Frame::IDENTITY && self.points.len() >= DIRECT_MIN_POINTS
    }
}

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
            let held = if direct { &job.sizes[1..levels] } else { &job.sizes[..levels] };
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
    for done in first..last {
        let (n, m) = (sizes[done], sizes[done + 1]);
        let output = &mut scratch.spare[..pad.total() + m];
        let input = &scratch.ext[..pad.total() + n];
        // Kept in the cache: the next level reads it at once.
        let level = Level { ext: input, n, topology, frame: Frame::IDENTITY, parallel, stubs, stream: false };
        scheme.refine(&level, &mut output[pad.before..pad.before + m]);
        fill_padding(output, m, pad, topology, phantom);
        std::mem::swap(&mut scratch.ext, &mut scratch.spare);
        stubs = if cuts_ends { next_stubs(stubs) } else { 0 };
        report(done + 1)?;
    }
    if !scratch.reuse {
        scratch.spare = Vec::new(); // the level before last is not read by the last: free it before `out` fills
    }
    let n = sizes[last];
    let ext = &scratch.ext[..pad.total() + n];
    scheme.refine(&Level { ext, n, topology, frame, parallel, stubs, stream: stream_out }, out);
    report(levels)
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
