//! Linear schemes as data: an arity and, per output slot, a mask of (offset, weight) pairs.
//!
//! Offsets are relative to vertex `P_k`; the first `vertex_slots` slots are points attached to `P_k`,
//! the others lie on edge `E_k`, in canonical order. One level of `chaikin` is
//! `[(0, ¾), (1, ¼)]`, `[(0, ¼), (1, ¾)]` with no vertex slot.

use crate::error::Error;
use crate::frame::Frame;
use crate::tolerance::{VERTEX_SLOT_CENTROID, WEIGHT_SUM};
use crate::{Padding, Point, Topology};

/// Largest arity and largest |offset| a user rule may have: enough for any published curve scheme,
/// small enough that a typo cannot ask for a padding of millions of points.
pub const MAX_ARITY: usize = 16;
pub const MAX_OFFSET: i32 = 32;

/// A linear subdivision rule. Build one with [`LinearScheme::new`]; it is immutable.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearScheme {
    rules: Vec<Vec<(i32, f64)>>,
    vertex_slots: usize,
    padding: Padding,
}

impl LinearScheme {
    /// Checks and builds a rule. `vertex_slots: None` counts the leading slots whose mask is centred on
    /// the vertex (weighted mean offset 0).
    ///
    /// ```
    /// use circlecut::LinearScheme;
    /// let chaikin = LinearScheme::new(2, vec![vec![(0, 0.75), (1, 0.25)], vec![(0, 0.25), (1, 0.75)]], None)?;
    /// assert_eq!(chaikin.vertex_slots(), 0);
    /// assert!(LinearScheme::new(2, vec![vec![(0, 0.5)], vec![(1, 1.0)]], None).is_err()); // weights must sum to 1
    /// # Ok::<(), circlecut::Error>(())
    /// ```
    pub fn new(arity: usize, rules: Vec<Vec<(i32, f64)>>, vertex_slots: Option<usize>) -> Result<Self, Error> {
        let bad = |reason: String| Err(Error::BadRule { reason });
        if !(2..=MAX_ARITY).contains(&arity) {
            return bad(format!("arity must be between 2 and {MAX_ARITY}, got {arity}"));
        }
        if rules.len() != arity {
            return bad(format!("arity {arity} needs {arity} slots, got {}", rules.len()));
        }
        for (slot, mask) in rules.iter().enumerate() {
            if mask.is_empty() {
                return bad(format!("slot {slot} has no (offset, weight) pair"));
            }
            if let Some(&(offset, _)) = mask.iter().find(|(o, _)| o.abs() > MAX_OFFSET) {
                return bad(format!("slot {slot}: offset {offset} is beyond ±{MAX_OFFSET}"));
            }
            if let Some(&(_, weight)) = mask.iter().find(|(_, w)| !w.is_finite()) {
                return bad(format!("slot {slot}: weight {weight} is not finite"));
            }
            let sum: f64 = mask.iter().map(|(_, w)| w).sum();
            if (sum - 1.0).abs() > WEIGHT_SUM {
                return bad(format!("slot {slot}: weights sum to {sum}, not 1 (a rule must reproduce constants)"));
            }
        }
        let vertex_slots = match vertex_slots {
            Some(v) if v < arity => v,
            Some(v) => return bad(format!("vertex_slots must be below the arity {arity}, got {v}")),
            None => rules.iter().take(arity - 1).take_while(|mask| centroid(mask).abs() <= VERTEX_SLOT_CENTROID).count(),
        };
        let offsets = rules.iter().flatten().map(|&(o, _)| o);
        let (lo, hi) = offsets.fold((0, 0), |(lo, hi), o| (lo.min(o), hi.max(o)));
        let padding = Padding { before: (-lo) as usize, after: hi as usize };
        Ok(LinearScheme { rules, vertex_slots, padding })
    }

    pub fn arity(&self) -> usize {
        self.rules.len()
    }

    pub fn vertex_slots(&self) -> usize {
        self.vertex_slots
    }

    pub fn rules(&self) -> &[Vec<(i32, f64)>] {
        &self.rules
    }

    pub(crate) fn padding(&self) -> Padding {
        self.padding
    }

    /// One level: `ext[padding.before + i] = P_i` with the padding filled; `out` is exactly a level long.
    pub(crate) fn refine(&self, ext: &[Point], n: usize, topology: Topology, out: &mut [Point], frame: Frame) {
        let base = self.padding.before;
        let apply = |mask: &[(i32, f64)], k: usize| {
            frame.to_world(
                mask.iter().fold(Point::ZERO, |acc, &(offset, w)| acc + ext[(base + k).wrapping_add_signed(offset as isize)] * w),
            )
        };
        let closed = topology.is_closed();
        let cut_ends = topology.keep_ends() && self.vertex_slots == 0;
        let mut o = 0;
        if cut_ends {
            out[0] = frame.to_world(ext[base]);
            o = 1;
        }
        let n_edges = if closed { n } else { n - 1 };
        for k in 0..n_edges {
            for mask in &self.rules {
                out[o] = apply(mask, k);
                o += 1;
            }
        }
        if !closed {
            for mask in &self.rules[..self.vertex_slots] {
                out[o] = apply(mask, n - 1);
                o += 1;
            }
            if cut_ends {
                out[o] = frame.to_world(ext[base + n - 1]);
            } else if topology.keep_ends() {
                // The B-spline vertex rules reach the ends only up to rounding; keep them exactly.
                out[0] = frame.to_world(ext[base]);
                out[o - 1] = frame.to_world(ext[base + n - 1]);
            }
        }
    }
}

fn centroid(mask: &[(i32, f64)]) -> f64 {
    mask.iter().map(|&(o, w)| o as f64 * w).sum()
}

pub(crate) fn chaikin() -> Vec<Vec<(i32, f64)>> {
    vec![vec![(0, 0.75), (1, 0.25)], vec![(0, 0.25), (1, 0.75)]]
}

pub(crate) fn dlg4(w: f64) -> Vec<Vec<(i32, f64)>> {
    vec![vec![(0, 1.0)], vec![(-1, -w), (0, 0.5 + w), (1, 0.5 + w), (2, -w)]]
}

pub(crate) fn quintic() -> Vec<Vec<(i32, f64)>> {
    vec![
        vec![(-1, 3.0 / 16.0), (0, 5.0 / 8.0), (1, 3.0 / 16.0)],
        vec![(-1, 1.0 / 32.0), (0, 15.0 / 32.0), (1, 15.0 / 32.0), (2, 1.0 / 32.0)],
    ]
}

pub(crate) fn quartic3() -> Vec<Vec<(i32, f64)>> {
    vec![
        vec![(-1, 5.0 / 27.0), (0, 17.0 / 27.0), (1, 5.0 / 27.0)],
        vec![(-1, 5.0 / 81.0), (0, 5.0 / 9.0), (1, 10.0 / 27.0), (2, 1.0 / 81.0)],
        vec![(-1, 1.0 / 81.0), (0, 10.0 / 27.0), (1, 5.0 / 9.0), (2, 5.0 / 81.0)],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_masks_are_valid_and_find_their_vertex_slots() {
        let cases = [(chaikin(), 0), (dlg4(1.0 / 16.0), 1), (quintic(), 1), (quartic3(), 1)];
        for (rules, v) in cases {
            let arity = rules.len();
            assert_eq!(LinearScheme::new(arity, rules, None).unwrap().vertex_slots(), v);
        }
    }

    #[test]
    fn bad_rules_are_refused_with_the_slot() {
        let err = LinearScheme::new(2, vec![vec![(0, 1.0)], vec![]], None).unwrap_err();
        assert!(err.to_string().contains("slot 1"), "{err}");
        let err = LinearScheme::new(2, vec![vec![(0, 1.0)], vec![(99, 1.0)]], None).unwrap_err();
        assert!(err.to_string().contains("offset 99"), "{err}");
        let err = LinearScheme::new(2, vec![vec![(0, f64::NAN)], vec![(1, 1.0)]], None).unwrap_err();
        assert!(err.to_string().contains("not finite"), "{err}");
        assert!(LinearScheme::new(1, vec![vec![(0, 1.0)]], None).is_err());
        assert!(LinearScheme::new(2, chaikin(), Some(2)).is_err());
    }

    #[test]
    fn padding_covers_the_offsets() {
        let wide = LinearScheme::new(2, vec![vec![(-3, 0.5), (0, 0.5)], vec![(4, 1.0)]], Some(0)).unwrap();
        assert_eq!(wide.padding(), Padding { before: 3, after: 4 });
    }
}
