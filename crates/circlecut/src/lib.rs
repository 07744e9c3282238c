//! # circlecut
//!
//! Curves in the plane by subdivision, built around J.-A. Lian's nonlinear circular-invariant
//! 4-point corner-cutting scheme (2012): every polygon with an incircle — every triangle, every
//! regular polygon, every tangential polygon — converges to exactly that circle, and the rule falls
//! back to Chaikin's where the data is not locally convex. Around it: the classic linear schemes and
//! the other nonlinear schemes the paper compares, all to one contract: `docs/schemes.md` in the
//! repository, which states every rule, output order, open end and degenerate case.
//!
//! The core is pure computation: no I/O, no allocation per level beyond two buffers, and no
//! allocation that can abort the process (a refused one is [`Error::Allocation`]).
//!
//! - [`registry`]: every built-in scheme and its metadata; [`Scheme`]: one with parameter values;
//! - [`subdivide`], [`subdivide_with`], [`subdivide_into`], [`subdivide_many`]: the level engine;
//! - [`Request`] and [`smooth_many`]: a whole ragged batch planned and smoothed in one call, its
//!   levels fixed, or chosen by accuracy span by span ([`Depth`], [`Goal`]);
//! - [`thresholds`]: every numerical threshold and limit, in one place.
//!
//! ```
//! use circlecut::{subdivide, Point, Scheme, Topology, DEFAULT_MAX_POINTS};
//!
//! // A square around the unit circle: every edge of every lian4 level stays tangent to it.
//! let square = [Point::new(1.0, 1.0), Point::new(-1.0, 1.0), Point::new(-1.0, -1.0), Point::new(1.0, -1.0)];
//! let curve = subdivide(&square, &Scheme::by_name("lian4")?, 8, Topology::Closed, DEFAULT_MAX_POINTS)?;
//! assert_eq!(curve.len(), 4 << 8);
//! for (i, &p) in curve.iter().enumerate() {
//!     let q = curve[(i + 1) % curve.len()];
//!     let distance = (p.cross(q - p) / (q - p).length()).abs(); // centre to the edge's line
//!     assert!((distance - 1.0).abs() < 1e-14);
//! }
//! # Ok::<(), circlecut::Error>(())
//! ```

/// The crate's README, whose examples run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod accuracy;
mod adaptive;
pub mod arcs;
mod borders;
mod boxes;
mod collection;
mod corners;
mod crossings;
mod engine;
mod error;
mod frame;
mod kernel;
mod point;
mod registry;
mod request;
mod rules;
mod scheme;
mod simplify;
#[cfg(test)]
mod testing;
pub mod thresholds;
mod topology;

pub use accuracy::{level_distance, Goal};
pub use borders::{
    borders, borders_knowing, merge_summaries, shares_a_vertex, vertex_summary, Borders, Known, VertexSummary,
};
pub use collection::{smooth_collection, Collection, CollectionProgress, OnInvalid, Runner, Smoothing, CHUNK_POINTS};
pub use corners::{corner_indices, corner_pieces, corners_of_batch, is_one_point, join_pieces, turning_degrees};
pub use crossings::{crossings, crossings_of_changed};
pub use engine::{
    check_points, level_sizes, padded, subdivide, subdivide_into, subdivide_many, subdivide_reporting, subdivide_with,
    Options, Progress,
};
pub use error::{Error, TEMPLATES};
pub use kernel::threads::{Threads, PARALLEL_MIN_POINTS};
pub use point::{as_points, as_points_mut, into_flat, Point};
pub use registry::{lookup, registry, Caveat, ParamInfo, Preserves, Range, SchemeInfo, Tap};
pub use request::{smooth_many, Depth, Request, Smoothed};
pub use rules::linear::{LinearScheme, MAX_ARITY, MAX_OFFSET};
pub use scheme::Scheme;
pub use simplify::simplify;
pub use thresholds::{DEFAULT_MAX_POINTS, MAX_LEVELS};
pub use topology::{fill_padding, phantom_after, phantom_before, Padding, Phantom, Topology};
