//! The checks a call makes once, before any work: point counts, finite coordinates, batch offsets.

use crate::error::Error;
use crate::frame::Frame;
use crate::{Point, Topology};

/// Enough points for the topology, every coordinate finite.
pub fn check_points(points: &[Point], topology: Topology) -> Result<(), Error> {
    let needed = topology.min_points();
    if points.len() < needed {
        return Err(Error::TooFewPoints { needed, got: points.len(), closed: topology.is_closed() });
    }
    match points.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(Error::NonFinite { index, x: points[index].x, y: points[index].y }),
        None => Ok(()),
    }
}

/// The point count checked and the frame of a single curve, in one pass over it ([`check_points`]'s
/// errors).
pub(crate) fn survey(points: &[Point], topology: Topology) -> Result<Frame, Error> {
    let needed = topology.min_points();
    if points.len() < needed {
        return Err(Error::TooFewPoints { needed, got: points.len(), closed: topology.is_closed() });
    }
    Frame::surveyed(points).ok_or_else(|| match check_points(points, topology) {
        Err(error) => error,
        // The survey found a non-finite coordinate, so the check does too.
        Ok(()) => Error::NonFinite { index: 0, x: f64::NAN, y: f64::NAN },
    })
}

/// The number of curves `offsets` describes: it starts at 0, never decreases, ends at `len`.
pub(crate) fn check_offsets(offsets: &[usize], len: usize) -> Result<usize, Error> {
    let bad = |index, reason: String| Err(Error::BadOffsets { index, reason });
    match offsets {
        [] => bad(0, "offsets must hold at least one entry (0)".into()),
        [first, ..] if *first != 0 => bad(0, format!("the first offset must be 0, got {first}")),
        [.., last] if *last != len => {
            bad(offsets.len() - 1, format!("the last offset must be {len} (the number of points), got {last}"))
        }
        _ => match offsets.windows(2).position(|w| w[1] < w[0]) {
            Some(i) => bad(i + 1, format!("offsets must not decrease, got {} after {}", offsets[i + 1], offsets[i])),
            None => Ok(offsets.len() - 1),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_are_checked_with_the_index_at_fault() {
        assert_eq!(check_offsets(&[0, 3, 5], 5), Ok(2));
        assert_eq!(check_offsets(&[0], 0), Ok(0));
        for (offsets, index) in [(&[][..], 0), (&[1, 5][..], 0), (&[0, 4][..], 1), (&[0, 3, 2, 5][..], 2)] {
            match check_offsets(offsets, 5) {
                Err(Error::BadOffsets { index: i, .. }) => assert_eq!(i, index, "{offsets:?}"),
                other => panic!("{offsets:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn the_survey_reports_what_the_check_reports() {
        let bad = [Point::new(0.0, 0.0), Point::new(1.0, f64::INFINITY), Point::new(2.0, 0.0)];
        assert_eq!(survey(&bad, Topology::Closed).unwrap_err(), check_points(&bad, Topology::Closed).unwrap_err());
        assert!(matches!(survey(&bad[..2], Topology::Closed), Err(Error::TooFewPoints { needed: 3, got: 2, .. })));
    }
}
