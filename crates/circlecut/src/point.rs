//! The plane point type and the few vector operations the rules need.

use std::ops::{Add, Mul, Neg, Sub};

/// A point (or a vector) in the plane, two `f64`.
///
/// The layout is `#[repr(C)]` `[x, y]`, so a flat `[x0, y0, x1, y1, …]` buffer can be viewed as points
/// without copying (see [`as_points`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point {
    /// The first coordinate.
    pub x: f64,
    /// The second coordinate.
    pub y: f64,
}

const _: () = assert!(std::mem::size_of::<Point>() == 2 * std::mem::size_of::<f64>());
const _: () = assert!(std::mem::align_of::<Point>() == std::mem::align_of::<f64>());

impl Point {
    /// The origin.
    pub const ZERO: Point = Point { x: 0.0, y: 0.0 };

    #[inline]
    /// The point `(x, y)`.
    pub const fn new(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    #[inline]
    /// The dot product.
    pub fn dot(self, other: Point) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// The z component of the 3D cross product: positive when `other` turns left of `self`.
    #[inline]
    pub fn cross(self, other: Point) -> f64 {
        self.x * other.y - self.y * other.x
    }

    #[inline]
    /// The square of the length, as a vector.
    pub fn length_squared(self) -> f64 {
        self.dot(self)
    }

    #[inline]
    /// The length, as a vector.
    pub fn length(self) -> f64 {
        self.length_squared().sqrt()
    }

    /// `(1 − t)·self + t·other`, computed as `self + t·(other − self)` so that a point cut from a
    /// zero-length edge is exactly that point: repeated vertices stay repeated at every level, and the
    /// rules' zero-length cases keep applying to them instead of to an edge of rounding noise.
    #[inline]
    pub fn lerp(self, other: Point, t: f64) -> Point {
        self + (other - self) * t
    }

    /// The vector turned a quarter turn clockwise: the right-hand normal direction of `self`.
    #[inline]
    pub fn right_normal(self) -> Point {
        Point::new(self.y, -self.x)
    }

    #[inline]
    /// Whether both coordinates are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Point {
    type Output = Point;
    #[inline]
    fn add(self, o: Point) -> Point {
        Point::new(self.x + o.x, self.y + o.y)
    }
}

impl Sub for Point {
    type Output = Point;
    #[inline]
    fn sub(self, o: Point) -> Point {
        Point::new(self.x - o.x, self.y - o.y)
    }
}

impl Neg for Point {
    type Output = Point;
    #[inline]
    fn neg(self) -> Point {
        Point::new(-self.x, -self.y)
    }
}

impl Mul<f64> for Point {
    type Output = Point;
    #[inline]
    fn mul(self, s: f64) -> Point {
        Point::new(self.x * s, self.y * s)
    }
}

/// The turn at `p` between the edges from `prev` and to `next`, from unit vectors so that no product
/// of lengths can leave the float64 range: `(sin θ, cos θ, |u|, |v|)` with sign of the sine positive
/// for a left turn; `None` when an edge is shorter than [`crate::thresholds::ZERO_LENGTH`].
#[inline]
pub(crate) fn unit_turn(prev: Point, p: Point, next: Point) -> Option<(f64, f64, f64, f64)> {
    let (u, v) = (p - prev, next - p);
    let (lu, lv) = (u.length(), v.length());
    if !(lu >= crate::thresholds::ZERO_LENGTH && lv >= crate::thresholds::ZERO_LENGTH) {
        return None;
    }
    let (u, v) = (u * (1.0 / lu), v * (1.0 / lv));
    Some((u.cross(v), u.dot(v), lu, lv))
}

/// Views a flat `[x0, y0, x1, y1, …]` slice as points; `None` when its length is odd.
///
/// ```
/// let flat = [0.0, 1.0, 2.0, 3.0];
/// let pts = circlecut::as_points(&flat).unwrap();
/// assert_eq!(pts[1], circlecut::Point::new(2.0, 3.0));
/// ```
pub fn as_points(flat: &[f64]) -> Option<&[Point]> {
    if flat.len() % 2 != 0 {
        return None;
    }
    // SAFETY: Point is repr(C) with two f64 fields, so it has the size and alignment of [f64; 2]
    // (asserted above); the new slice covers exactly the bytes of `flat`.
    Some(unsafe { std::slice::from_raw_parts(flat.as_ptr().cast::<Point>(), flat.len() / 2) })
}

/// Views a flat mutable `[x0, y0, x1, y1, …]` slice as points; `None` when its length is odd.
pub fn as_points_mut(flat: &mut [f64]) -> Option<&mut [Point]> {
    if flat.len() % 2 != 0 {
        return None;
    }
    // SAFETY: as in `as_points`; the exclusive borrow of `flat` moves to the new slice.
    Some(unsafe { std::slice::from_raw_parts_mut(flat.as_mut_ptr().cast::<Point>(), flat.len() / 2) })
}

/// Turns points into a flat `[x0, y0, x1, y1, …]` vector without copying.
pub fn into_flat(points: Vec<Point>) -> Vec<f64> {
    let mut points = std::mem::ManuallyDrop::new(points);
    let (ptr, len, cap) = (points.as_mut_ptr(), points.len(), points.capacity());
    // SAFETY: same layout argument as `as_points`; the allocation was made for `cap` Points, which
    // is exactly `2 * cap` f64 of the same alignment, and ownership moves to the new Vec.
    unsafe { Vec::from_raw_parts(ptr.cast::<f64>(), 2 * len, 2 * cap) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lerp_of_a_zero_length_edge_is_exact() {
        let a = Point::new(0.1, 0.7);
        assert_eq!(a.lerp(Point::new(-3.3, 1e-9), 0.0), a);
        for t in [0.25, 0.3, 0.75, 0.1234567] {
            assert_eq!(a.lerp(a, t), a);
        }
    }

    #[test]
    fn cross_sign_is_left_turn_positive() {
        assert!(Point::new(1.0, 0.0).cross(Point::new(0.0, 1.0)) > 0.0);
        assert_eq!(Point::new(1.0, 0.0).right_normal(), Point::new(0.0, -1.0));
    }

    #[test]
    fn flat_round_trip() {
        let pts = vec![Point::new(1.0, 2.0), Point::new(3.0, 4.0)];
        let flat = into_flat(pts.clone());
        assert_eq!(flat, vec![1.0, 2.0, 3.0, 4.0]);
        assert_eq!(as_points(&flat).unwrap(), &pts[..]);
        assert!(as_points(&flat[..3]).is_none());
    }
}
