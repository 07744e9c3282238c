//! Every numerical threshold and limit of circlecut, in one place.
//!
//! These are not the `tolerance` a caller gives (a distance to the limit curve). The rules are
//! exact formulas; the thresholds below only decide which branch of a rule applies to
//! (nearly) degenerate data. They are scale-free: each compares a sine or a ratio, never a length.

/// Default `ε` of `lian4`: a vertex counts as turning only when `|sin θ| > ε`, where `θ` is its
/// turning angle. Below it the edge takes Chaikin's rule (docs/schemes.md §3, step 1). Also the sine below which
/// a triple counts as collinear for `lian3`/`lian3b`, whose circle is then a line.
pub const TURN_SINE: f64 = 1e-12;

/// How close the weights of one slot of a user-defined linear rule must sum to 1
/// (a subdivision rule has to reproduce constants to be affine invariant).
pub const WEIGHT_SUM: f64 = 1e-12;

/// A slot of a linear rule whose weighted mean offset is within this of 0 is attached to the vertex
/// (used only when the user does not say how many vertex slots a rule has).
pub const VERTEX_SLOT_CENTROID: f64 = 1e-12;

/// Two normals count as opposite (a hairpin: the circle through the points is not defined by them)
/// when they are within this angle, in radians, of it: `|n₀ + n₁| ≤ HAIRPIN`, and the circle average
/// of the circle-average schemes is then the linear one (docs/schemes.md §6). Rounding puts the sign of
/// a nearly opposite pair's angle in doubt only far below it.
pub const HAIRPIN: f64 = 1e-8;

/// Default point budget: the largest output a call may produce (docs/schemes.md §10).
pub const DEFAULT_MAX_POINTS: usize = 50_000_000;

/// Most levels one call may ask for. Every scheme at least doubles a closed polygon per level, so the
/// point budget stops a growing curve long before; the cap stops the one curve that does not grow
/// (two points, open, ends not kept, cut by a binary corner-cutting rule) from looping for ever.
pub const MAX_LEVELS: usize = 64;

/// The finest `tolerance` a curve can be smoothed to, as a fraction of its extent (the larger side of
/// its bounding box): finer than this, the rounding of float64 points over a few dozen levels is as
/// large as the tolerance, so no level could be shown to reach it, and a finer one is refused at
/// once instead of after the point budget is spent ([`crate::Error::TooFine`]; not used by any rule).
pub const FINEST_TOLERANCE: f64 = 1e-13;

/// The ratio of successive level distances assumed at least when a tolerance bounds the distance
/// to the limit curve: a curve with a continuous tangent converges at least this fast once its cuts
/// settle (measured: 1/4 for every scheme here, from level 2 on, on the paper's shapes). The bound
/// at level `L` is `d_L / (1 − r)`, `d_L` the distance from level `L` to `L + 1` and `r` the larger of
/// this and the last measured ratio `d_L / d_{L−1}` ([`crate::Depth::Accuracy`]).
pub const SLOWEST_DECAY: f64 = 0.25;

/// The share of a tolerance that one span's bound may take when levels are chosen span by span
/// (`crate::adaptive`): the rest is left to the joints of two depths and to thinning, which keeps
/// fewer points the more it is left.
pub const SPAN_SHARE: f64 = 0.25;

/// The share of a `max_segment` that one span's own edges may take when levels are chosen span by
/// span (`crate::adaptive`): the segment that joins it to a finer neighbour may be longer than either
/// side's edges (by a quarter of an edge for Chaikin's cuts).
pub const SEGMENT_SHARE: f64 = 0.8;

/// A ratio of successive level distances above this means the levels have not settled yet: no
/// bound on the distance to the limit is trusted at that level.
pub const UNSETTLED_DECAY: f64 = 0.9;

/// Levels in a row with a ratio above [`UNSETTLED_DECAY`], from level 3 on, after which a tolerance
/// is given up on ([`crate::Error::NotSettling`]): the curve's levels do not settle.
pub const UNSETTLED_LEVELS: usize = 3;

/// The largest tangent jump at a joint of an arc spline (radians): pieces merge only where their
/// tangents agree to this ([`crate::arcs::fit`]).
pub const JOINT_ANGLE: f64 = 1e-9;

/// An arc whose chord leaves its start tangent by less than this sine is written as a segment: its
/// tangent jump, about twice that angle, is below [`JOINT_ANGLE`] ([`crate::arcs::fit`]).
pub const STRAIGHT_ARC: f64 = 1e-10;

/// The share of an arc spline's tolerance left for writing it: the level's distance to the limit
/// and the arcs' to the level take the rest ([`crate::arcs::fit_goal`]), so a file whose numbers
/// move the path by at most this share of the tolerance still holds the curve within it.
pub const WRITTEN_SHARE: f64 = 0.1;

/// A polygon has an incircle when one circle is tangent to every edge line within this fraction of
/// its radius (used to find and draw incircles, not by any rule).
pub const INCIRCLE_RESIDUAL: f64 = 1e-9;

/// Edges shorter than this (2⁻²⁵⁰) count as zero length. The core first scales the coordinates by an
/// exact power of two so that the largest lies within 2^±100, so this is below 2⁻¹⁵⁰ of the polygon's
/// size, far below the rounding of any of its coordinates; above it, products of two squared lengths
/// are normal float64 numbers.
pub const ZERO_LENGTH: f64 = 5.527147875260445e-76;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_length_is_exactly_two_to_the_minus_250() {
        assert_eq!(ZERO_LENGTH, 2f64.powi(-250));
        assert!((ZERO_LENGTH * ZERO_LENGTH * ZERO_LENGTH * ZERO_LENGTH).is_normal());
    }
}
