//! The level loop of a point-normal scheme (`circle_spline`, `incircle_spline`): a level's state is
//! its points and their normals, carried from level to level between two buffers of pairs. The last
//! level is made straight from the level two before it, each pair of the level between computed
//! where the last one needs it, so the largest level of pairs but one is never stored; only the last
//! level's points are kept, mapped back out of the curve's frame, into the caller's output.

use super::levels::Job;
use crate::error::Error;
use crate::kernel::buffers::try_zeroed;
use crate::rules::circle_average::Pair;
use crate::rules::lane_riesenfeld::{level, PairRule, Source};
use crate::rules::LOCAL_PADDING;
use crate::{fill_padding, Phantom, Point};

/// Runs `job` (at least one level) with `rule` into `out`, exactly the last level long.
pub(crate) fn run(job: &Job, rule: &dyn PairRule, out: &mut [Point]) -> Result<(), Error> {
    let Job { points, sizes, topology, frame, parallel, progress, .. } = *job;
    let report = |done: usize| match progress {
        Some(progress) if !progress(done, sizes.len() - 1) => Err(Error::Interrupted { levels: done }),
        _ => Ok(()),
    };
    let (n, levels, pad) = (points.len(), sizes.len() - 1, LOCAL_PADDING);
    let mut ext = crate::kernel::buffers::try_with_capacity(pad.total() + n)?;
    ext.resize(pad.before, Point::ZERO);
    ext.extend(points.iter().map(|&p| frame.to_local(p)));
    ext.resize(pad.total() + n, Point::ZERO);
    fill_padding(&mut ext, n, pad, topology, Phantom::Mirror);
    let first = rule.initial_len(n, topology);
    // Levels 1 … L − 2 are stored; the last is made from level L − 2 directly (Source::Next).
    let stored = levels.saturating_sub(2);
    let largest = sizes[1..=stored].iter().copied().fold(first, usize::max);
    let mut from = try_zeroed::<Pair>(largest)?;
    rule.initial(&ext, n, topology, &mut from[..first]);
    drop(ext);
    let mut to = try_zeroed::<Pair>(if stored > 0 { largest } else { 0 })?;
    let (degree, mut len) = (rule.degree(), first);
    for done in 0..stored {
        let next = sizes[done + 1];
        level(Source::Stored(&from[..len]), degree, topology, parallel, &mut to[..next], |q| *q);
        std::mem::swap(&mut from, &mut to);
        len = next;
        report(done + 1)?;
    }
    drop(to);
    let source = if levels >= 2 {
        Source::Next { input: &from[..len], len: sizes[levels - 1] }
    } else {
        Source::Stored(&from[..len])
    };
    level(source, degree, topology, parallel, out, |q| frame.to_world(q.p));
    if levels >= 2 {
        report(levels - 1)?;
    }
    report(levels)
}
