//! The local frame the rules compute in: coordinates relative to the centre of the input's bounding
//! box, scaled by an exact power of two when they are far from 1.
//!
//! Why: rounding is relative to the size of a coordinate, while the rules' decisions (is this vertex
//! collinear? is this turn above ε?) are about the curve. A curve 1 m wide at UTM coordinates of
//! 5·10⁵ m would carry rounding noise of 10⁻¹⁰ in its turn sines, over `lian4`'s ε = 10⁻¹²; centred,
//! the noise is relative to the curve itself. The power of two keeps products of lengths inside the
//! float64 range for coordinates near its ends, and changes nothing else: every rule is homogeneous.

use crate::Point;

/// Beyond `2^±RANGE_EXPONENT` the rules' fourth powers of lengths could leave the float64 range.
const RANGE_EXPONENT: f64 = 100.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Frame {
    origin: Point,
    factor: f64,
    back: f64,
}

impl Frame {
    pub const IDENTITY: Frame = Frame { origin: Point::ZERO, factor: 1.0, back: 1.0 };

    /// The frame centred on the bounding box of `points` (not empty, all finite).
    pub fn around(points: &[Point]) -> Frame {
        let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| {
            (Point::new(lo.x.min(p.x), lo.y.min(p.y)), Point::new(hi.x.max(p.x), hi.y.max(p.y)))
        });
        let origin = lo * 0.5 + hi * 0.5;
        let half = (hi.x - origin.x).max(origin.x - lo.x).max(hi.y - origin.y).max(origin.y - lo.y);
        if half == 0.0 || (half < RANGE_EXPONENT.exp2() && half > (-RANGE_EXPONENT).exp2()) {
            return Frame { origin, ..Frame::IDENTITY };
        }
        let exponent = (-half.log2().round()).clamp(-1000.0, 1000.0);
        Frame { origin, factor: exponent.exp2(), back: (-exponent).exp2() }
    }

    /// Whether mapping back can leave the float64 range (only for coordinates near its ends).
    pub fn rescales(self) -> bool {
        self.factor != 1.0
    }

    #[inline]
    pub fn to_local(self, p: Point) -> Point {
        (p - self.origin) * self.factor
    }

    #[inline]
    pub fn to_world(self, q: Point) -> Point {
        q * self.back + self.origin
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
    fn a_single_repeated_point_is_its_own_frame() {
        let frame = Frame::around(&[Point::new(3.0, 4.0); 3]);
        assert_eq!(frame.to_local(Point::new(3.0, 4.0)), Point::ZERO);
        assert_eq!(frame.to_world(Point::ZERO), Point::new(3.0, 4.0));
    }
}
