//! How many points each level makes, and the point budget, checked before any work starts. Every
//! size is computed with checked arithmetic: a size that does not fit a `usize` is over any budget.

use crate::error::Error;
use crate::thresholds::MAX_LEVELS;
use crate::{Scheme, Topology};

/// The size of one level's output: `a·n` closed; open, `v` points per vertex and `a − v` per edge,
/// plus the two kept end points of a corner-cutting rule (`v = 0`); `None` when it overflows.
pub(crate) fn level_len(arity: usize, vertex_slots: usize, n: usize, topology: Topology) -> Option<usize> {
    match topology {
        Topology::Closed => arity.checked_mul(n),
        Topology::Open { keep_ends } => {
            let edges = arity.checked_sub(vertex_slots)?.checked_mul(n.saturating_sub(1))?;
            let ends = if keep_ends && vertex_slots == 0 && n > 0 { 2 } else { 0 };
            vertex_slots.checked_mul(n)?.checked_add(edges)?.checked_add(ends)
        }
    }
}

/// The point counts of levels `0 ..= levels`, refused when one is over the budget.
///
/// ```
/// use circlecut::{level_sizes, Scheme, Topology};
/// let sizes = level_sizes(&Scheme::by_name("chaikin")?, 4, 3, Topology::Closed, 1000)?;
/// assert_eq!(sizes, vec![4, 8, 16, 32]);
/// assert!(level_sizes(&Scheme::by_name("chaikin")?, 4, 63, Topology::Closed, usize::MAX).is_err()); // 2⁶⁵ points
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn level_sizes(
    scheme: &Scheme,
    n: usize,
    levels: usize,
    topology: Topology,
    max_points: usize,
) -> Result<Vec<usize>, Error> {
    if levels > MAX_LEVELS {
        return Err(Error::TooManyLevels { levels, max: MAX_LEVELS });
    }
    let needed = scheme.min_points(topology);
    if levels > 0 && n < needed {
        return Err(Error::TooFewPoints { needed, got: n, closed: topology.is_closed() });
    }
    let mut sizes = Vec::with_capacity(levels + 1);
    sizes.push(n);
    for level in 1..=levels {
        let size =
            if level == 1 { scheme.first_level_len(n, topology) } else { scheme.level_len(sizes[level - 1], topology) };
        match size {
            Some(size) if size <= max_points => sizes.push(size),
            // Over the budget, or past usize: the levels after it only grow.
            size => {
                let size = size.and_then(|_| final_size(scheme, n, levels, topology));
                return Err(Error::TooManyPoints { size, levels, budget: max_points });
            }
        }
    }
    Ok(sizes)
}

/// The size of the last level, `None` if it does not fit a `usize`.
fn final_size(scheme: &Scheme, n: usize, levels: usize, topology: Topology) -> Option<usize> {
    let first = scheme.first_level_len(n, topology)?;
    (1..levels).try_fold(first, |size, _| scheme.level_len(size, topology))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_that_overflow_are_over_any_budget() {
        let chaikin = Scheme::by_name("chaikin").unwrap();
        let err = level_sizes(&chaikin, usize::MAX / 2 + 1, 1, Topology::Closed, usize::MAX).unwrap_err();
        assert_eq!(err, Error::TooManyPoints { size: None, levels: 1, budget: usize::MAX });
        let err = level_sizes(&chaikin, 3, 64, Topology::Closed, usize::MAX).unwrap_err();
        assert!(matches!(err, Error::TooManyPoints { size: None, levels: 64, .. }), "{err:?}");
        let err = level_sizes(&chaikin, 3, 10, Topology::Closed, 1000).unwrap_err();
        assert_eq!(err, Error::TooManyPoints { size: Some(3 << 10), levels: 10, budget: 1000 });
    }

    #[test]
    fn curves_too_short_for_their_topology_have_no_edges() {
        assert_eq!(level_len(2, 0, 0, Topology::Open { keep_ends: true }), Some(0));
        assert_eq!(level_len(2, 0, 1, Topology::Open { keep_ends: true }), Some(2));
        assert_eq!(level_len(3, 1, 1, Topology::Open { keep_ends: false }), Some(1));
    }
}
