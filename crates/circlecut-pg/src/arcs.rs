//! `circlecut_arcs(geom, tolerance, ...)`: a scheme's limit curve as circular arcs and segments,
//! within `tolerance` of it, as the curved geometry types PostGIS reads (CIRCULARSTRING,
//! COMPOUNDCURVE, CURVEPOLYGON, MULTICURVE, MULTISURFACE). The fit is the Python package's
//! (`circlecut.arcs.limit`): a level within half the tolerance of the limit, then arcs within the
//! rest of points on that level's curve (for a corner cutter that keeps incircles, its touch points
//! with their tangents).

use circlecut_core::arcs::{fit_goal, fit_level, Primitive, Through};
use circlecut_core::{
    corner_indices, corner_pieces, is_one_point, smooth_many, Depth, Goal, Point, Preserves, Request, Scheme, Threads,
    Topology,
};

use crate::wkb::{self, Shape, Writer};
use crate::Curve;

const CIRCULARSTRING: u32 = 8;
const COMPOUNDCURVE: u32 = 9;
const CURVEPOLYGON: u32 = 10;
const MULTICURVE: u32 = 11;
const MULTISURFACE: u32 = 12;

/// The arcs of one open or closed piece of a curve.
fn fit_limit(scheme: &Scheme, points: &[Point], closed: bool, tolerance: f64) -> Result<Vec<Primitive>, String> {
    // The level and the arcs share all of the tolerance but the share left for writing them.
    let tolerance = fit_goal(tolerance);
    let goal = Goal { tolerance: Some(tolerance), max_segment: None };
    let request =
        Request { thin: false, threads: Threads::Fixed(1), ..Request::default() }.with_depth(Depth::Accuracy(goal));
    let done = smooth_many(points, &[0, points.len()], &[closed], scheme, &request, None).map_err(|e| e.to_string())?;
    let (level, bound) = (done.levels[0], done.bounds[0]);
    // The level is within `bound` (at most half of that) of the limit: the arcs take the rest.
    let topology = if closed { Topology::Closed } else { Topology::Open { keep_ends: true } };
    // A curve within the tolerance as it is (level 0): through its own points, as the Python package.
    let through = if scheme.carries_normals() || level == 0 {
        Through::Points
    } else if scheme.preserves() == Preserves::Incircle {
        Through::TouchPoints
    } else {
        Through::Midpoints
    };
    let mut pieces = fit_level(&done.coords, topology, tolerance - bound, through).map_err(|e| e.to_string())?.pieces;
    if !closed && !pieces.is_empty() {
        // The kept ends are the polygon's own, not their rounding through the level's arithmetic.
        let last = pieces.len() - 1;
        set_start(&mut pieces[0], points[0]);
        set_end(&mut pieces[last], points[points.len() - 1]);
    }
    Ok(pieces)
}

fn set_start(piece: &mut Primitive, p: Point) {
    match piece {
        Primitive::Line { start, .. } | Primitive::Arc { start, .. } => *start = p,
    }
}

fn set_end(piece: &mut Primitive, p: Point) {
    match piece {
        Primitive::Line { end, .. } | Primitive::Arc { end, .. } => *end = p,
    }
}

/// A curve's arcs: whole, or piece by piece between its kept corners (the tangent may jump there).
fn curve_arcs(
    scheme: &Scheme,
    curve: &Curve,
    tolerance: f64,
    keep_corners: Option<f64>,
) -> Result<Vec<Primitive>, String> {
    let found = match keep_corners {
        Some(angle) if !curve.points.is_empty() && curve.points.iter().all(|p| p.is_finite()) => {
            corner_indices(&curve.points, curve.closed, Some(angle), &[]).map_err(|e| e.to_string())?
        }
        _ => Vec::new(),
    };
    if found.is_empty() {
        return fit_limit(scheme, &curve.points, curve.closed, tolerance);
    }
    let mut out = Vec::new();
    for piece in corner_pieces(&curve.points, curve.closed, &found) {
        if !is_one_point(&piece) {
            out.extend(fit_limit(scheme, &piece, false, tolerance)?);
        }
    }
    Ok(out)
}

fn point(out: &mut Writer, p: Point) {
    out.bytes.extend_from_slice(&p.x.to_le_bytes());
    out.bytes.extend_from_slice(&p.y.to_le_bytes());
}

/// A CIRCULARSTRING when every piece is an arc (each by its start, its midpoint and its end), else a
/// COMPOUNDCURVE of its straight and circular runs; a closed curve ends exactly where it starts.
/// `srid` goes on the outermost header.
fn write_curve(out: &mut Writer, pieces: &[Primitive], closed: bool, srid: Option<i32>) {
    let start = pieces[0].start();
    let end_of = |k: usize| if closed && k + 1 == pieces.len() { start } else { pieces[k].end() };
    let is_arc = |p: &Primitive| matches!(p, Primitive::Arc { .. });
    let mut runs: Vec<(bool, Vec<Point>)> = Vec::new();
    for (k, piece) in pieces.iter().enumerate() {
        let arc = is_arc(piece);
        if runs.last().is_none_or(|r| r.0 != arc) {
            runs.push((arc, vec![piece.start()]));
        }
        let run = &mut runs.last_mut().expect("a run was just pushed").1;
        if arc {
            run.push(piece.at(0.5));
        }
        run.push(end_of(k));
    }
    let run_of = |out: &mut Writer, (arc, points): &(bool, Vec<Point>), srid: Option<i32>| {
        out.header(if *arc { CIRCULARSTRING } else { wkb::LINESTRING }, srid);
        out.u32(points.len() as u32);
        for &p in points {
            point(out, p);
        }
    };
    if runs.len() == 1 && runs[0].0 {
        run_of(out, &runs[0], srid);
        return;
    }
    out.header(COMPOUNDCURVE, srid);
    out.u32(runs.len() as u32);
    for run in &runs {
        run_of(out, run, None);
    }
}

/// The geometry's curves fitted, written as the curved types; `srid` on the outermost one.
pub fn write_arcs<'a>(
    shape: &Shape,
    srid: Option<i32>,
    fitted: &mut impl Iterator<Item = &'a Vec<Primitive>>,
    out: &mut Writer,
) {
    match shape {
        Shape::LineString(line) if !line.is_empty() => {
            let pieces = fitted.next().map_or(&[][..], |p| p.as_slice());
            if pieces.is_empty() {
                out.shape(shape, srid);
            } else {
                write_curve(out, pieces, false, srid);
            }
        }
        Shape::Polygon(rings) => {
            out.header(CURVEPOLYGON, srid);
            out.u32(rings.len() as u32);
            for ring in rings {
                let pieces = fitted.next().map_or(&[][..], |p| p.as_slice());
                if pieces.is_empty() {
                    out.shape(&Shape::LineString(ring.clone()), None);
                } else {
                    write_curve(out, pieces, true, None);
                }
            }
        }
        Shape::Multi(kind, parts) => {
            let kind = match *kind {
                wkb::MULTILINESTRING => MULTICURVE,
                wkb::MULTIPOLYGON => MULTISURFACE,
                other => other,
            };
            out.header(kind, srid);
            out.u32(parts.len() as u32);
            for part in parts {
                write_arcs(part, None, fitted, out);
            }
        }
        other => out.shape(other, srid),
    }
}

/// Every curve of `geometry` (EWKB) as arcs within `tolerance` of its limit curve, as EWKB.
pub fn arcs(
    geometry: &wkb::Geometry,
    scheme: &Scheme,
    tolerance: f64,
    keep_corners: Option<f64>,
) -> Result<Vec<u8>, String> {
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(format!("tolerance must be a finite number > 0, got {tolerance}"));
    }
    let mut curves = Vec::new();
    crate::collect(&geometry.shape, "", &mut curves);
    let fitted = curves
        .iter()
        .map(|c| curve_arcs(scheme, c, tolerance, keep_corners).map_err(|e| format!("{}: {e}", c.name)))
        .collect::<Result<Vec<_>, _>>()?;
    let mut out = Writer::default();
    write_arcs(&geometry.shape, geometry.srid, &mut fitted.iter(), &mut out);
    Ok(out.bytes)
}
