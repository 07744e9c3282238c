//! The local frame the rules compute in: coordinates relative to the centre of the input's bounding
//! box, scaled by an exact power of two when they are far from 1.
//!
//! Why: rounding is relative to the size of a coordinate, while the rules' decisions (is this vertex
//! collinear? is this turn above ε?) are about the curve. A curve 1 m wide at UTM coordinates of
//! 5·10⁵ m would carry rounding noise of 10⁻¹⁰ in its turn sines, over `lian4`'s ε = 10⁻¹²; centred,
//! the noise is relative to the curve itself. The power of two keeps products of lengths inside the
//! float64 range for coordinates near its ends, and changes nothing else: every rule is homogeneous.

use crate::kernel::with_widest_vectors;
use crate::Point;

/// Beyond `2^±RANGE_EXPONENT` the rules' fourth powers of lengths could leave the float64 range.
const RANGE_EXPONENT: f64 = 100.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Frame {
    origin: Point,
    factor: f64,
    back: f64,
}

with_widest_vectors! {
    fn survey(points: &[Point]) -> Option<Frame> {
        // Independent lanes (even ones x, odd ones y), so that the loop runs several at once instead
        // of waiting on one running minimum.
        const LANES: usize = 16;
        // SAFETY: Point is repr(C) with two f64 fields (see `as_points`): `points` is 2·len f64.
        let flat = unsafe { std::slice::from_raw_parts(points.as_ptr().cast::<f64>(), 2 * points.len()) };
        let (mut lo, mut hi, mut nan) = ([f64::INFINITY; LANES], [f64::NEG_INFINITY; LANES], [0.0f64; LANES]);
        let chunks = flat.chunks_exact(LANES);
        let rest = chunks.remainder();
        for chunk in chunks {
            for j in 0..LANES {
                lo[j] = lo[j].min(chunk[j]);
                hi[j] = hi[j].max(chunk[j]);
                nan[j] += chunk[j] * 0.0; // stays 0 unless a value is infinite or NaN
            }
        }
        for (j, &v) in rest.iter().enumerate() {
            lo[j] = lo[j].min(v);
            hi[j] = hi[j].max(v);
            nan[j] += v * 0.0;
        }
        if nan.iter().any(|&v| v != 0.0) {
            return None;
        }
        let fold = |lanes: &[f64; LANES], first: usize, pick: fn(f64, f64) -> f64| {
            lanes.iter().skip(first).step_by(2).copied().fold(lanes[first], pick)
        };
        let low = Point::new(fold(&lo, 0, f64::min), fold(&lo, 1, f64::min));
        let high = Point::new(fold(&hi, 0, f64::max), fold(&hi, 1, f64::max));
        Some(Frame::of_box(low, high))
    }
}

impl Frame {
    pub(crate) const IDENTITY: Frame = Frame { origin: Point::ZERO, factor: 1.0, back: 1.0 };

    /// The frame centred on the bounding box of `points` (not empty, all finite).
    pub(crate) fn around(points: &[Point]) -> Frame {
        Frame::surveyed(points).unwrap_or(Frame::IDENTITY)
    }

    /// [`Frame::around`] and the check that every point is finite, in one pass over `points` (not
    /// empty): `None` if one is not. This pass reads the whole input before any level, so it runs
    /// on the widest vectors the CPU has (perf: a quarter of a lian4 level over a 4,096-point ring
    /// on baseline x86-64 vectors).
    pub(crate) fn surveyed(points: &[Point]) -> Option<Frame> {
        survey(points)
    }

    fn of_box(lo: Point, hi: Point) -> Frame {
        let origin = lo * 0.5 + hi * 0.5;
        let half = (hi.x - origin.x).max(origin.x - lo.x).max(hi.y - origin.y).max(origin.y - lo.y);
        if half == 0.0 || (half < RANGE_EXPONENT.exp2() && half > (-RANGE_EXPONENT).exp2()) {
            return Frame { origin, ..Frame::IDENTITY };
        }
        let exponent = (-half.log2().round()).clamp(-1000.0, 1000.0);
        Frame { origin, factor: exponent.exp2(), back: (-exponent).exp2() }
    }

    /// Whether mapping back can leave the float64 range (only for coordinates near its ends).
    pub(crate) fn rescales(self) -> bool {
        self.factor != 1.0
    }

    /// Whether the points themselves are moderate numbers (every coordinate below `2^(RANGE_EXPONENT + 1)`
    /// in size, and the curve not tiny): then a rule that takes no decisions may compute in their own
    /// frame without leaving the float64 range.
    pub(crate) fn is_moderate(self) -> bool {
        !self.rescales() && self.origin.x.abs().max(self.origin.y.abs()) < RANGE_EXPONENT.exp2()
    }

    #[inline]
    pub(crate) fn to_local(self, p: Point) -> Point {
        (p - self.origin) * self.factor
    }

    #[inline]
    pub(crate) fn to_world(self, q: Point) -> Point {
        q * self.back + self.origin
    }

    /// A length in the frame, in world units (exact: the scale is a power of two).
    pub(crate) fn to_world_length(self, length: f64) -> f64 {
        length * self.back
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centres_on_the_bounding_box_and_scales_only_far_from_one() {
        let frame = Frame::around(&[Point::new(5e5, 1e6), Point::new(5e5 + 2.0, 1e6 + 1.0)]);
        assert_eq!(frame.to_local(Point::new(5e5, 1e6)), Point::new(-1.0, -0.5));
        assert!(!frame.rescales());
        let huge = Frame::around(&[Point::new(-1e300, 0.0), Point::new(1e300, 1.0)]);
        assert!(huge.rescales() && huge.to_local(Point::new(1e300, 0.0)).x.abs() < 2.0);
        let tiny = Frame::around(&[Point::new(0.0, 0.0), Point::new(1e-300, 0.0)]);
        assert!(tiny.rescales() && tiny.to_local(Point::new(1e-300, 0.0)).x > 0.5);
    }

    #[test]
    fn the_survey_finds_the_box_and_every_non_finite_point() {
        for n in [1usize, 3, 4, 5, 9, 100] {
            let points: Vec<Point> = (0..n).map(|i| Point::new(i as f64 - 3.0, 10.0 - (i * i) as f64)).collect();
            let frame = Frame::surveyed(&points).unwrap();
            let (lo, hi) = (Point::new(-3.0, 10.0 - ((n - 1) * (n - 1)) as f64), Point::new(n as f64 - 4.0, 10.0));
            assert_eq!(frame.to_local(lo * 0.5 + hi * 0.5), Point::ZERO, "n {n}");
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for at in 0..n {
                    let mut broken = points.clone();
                    broken[at].y = bad;
                    assert!(Frame::surveyed(&broken).is_none(), "n {n} at {at} {bad}");
                }
            }
        }
    }

    #[test]
    fn a_single_repeated_point_is_its_own_frame() {
        let frame = Frame::around(&[Point::new(3.0, 4.0); 3]);
        assert_eq!(frame.to_local(Point::new(3.0, 4.0)), Point::ZERO);
        assert_eq!(frame.to_world(Point::ZERO), Point::new(3.0, 4.0));
    }
}
