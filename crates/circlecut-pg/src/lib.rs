//! circlecut inside PostgreSQL: `CREATE EXTENSION circlecut;` (after PostGIS) gives
//! `circlecut_smooth(geometry, ...)` and `circlecut_schemes()`. Geometry crosses as EWKB (the SQL
//! wrappers call `ST_AsEWKB` and `ST_GeomFromEWKB`); the curves of one geometry go to the core in
//! one ragged batch. Every error is a PostgreSQL error in the core's words, never a crash.

use circlecut_core::{
    borders, registry, smooth_collection, smooth_many, Collection, Depth, Error, Goal, OnInvalid, Point, Request,
    Scheme, Threads,
};
use pgrx::prelude::*;
use pgrx::JsonB;

mod arcs;
mod coverage;
mod wkb;

use wkb::{Geometry, Shape, Writer};

pgrx::pg_module_magic!();

/// A PostgreSQL error with SQLSTATE 22023 (invalid parameter value); it does not return.
fn refuse(message: String) -> ! {
    ereport!(ERROR, PgSqlErrorCode::ERRCODE_INVALID_PARAMETER_VALUE, message);
}

/// How the geometry is smoothed: the scheme, the core's request and the corners to keep.
struct Plan {
    scheme: Scheme,
    request: Request,
    keep_corners: Option<f64>,
}

fn plan(
    scheme: &str,
    levels: Option<i32>,
    tolerance: Option<f64>,
    keep_corners: Option<f64>,
    params: Option<JsonB>,
) -> Result<Plan, String> {
    let mut chosen = Scheme::by_name(scheme).map_err(|e| e.to_string())?;
    if let Some(JsonB(params)) = params {
        let serde_json::Value::Object(params) = params else {
            return Err(format!("params must be a JSON object of numbers, e.g. '{{\"kappa\": 0.9}}', got {params}"));
        };
        for (name, value) in params {
            let Some(value) = value.as_f64() else {
                return Err(format!("params: {name} must be a number, got {value}"));
            };
            chosen = chosen.with_param(&name, value).map_err(|e| e.to_string())?;
        }
    }
    let depth = match (levels, tolerance) {
        (Some(_), Some(_)) => return Err("give levels, or tolerance to choose them, not both".into()),
        (Some(levels), None) => {
            Depth::Levels(usize::try_from(levels).map_err(|_| format!("levels must be 0 or more, got {levels}"))?)
        }
        (None, Some(tolerance)) => Depth::Accuracy(Goal { tolerance: Some(tolerance), max_segment: None }),
        (None, None) => Depth::Levels(1),
    };
    // One thread per call: PostgreSQL's parallel query spreads the rows over its own workers.
    // In a coverage, geometry that smoothing would make invalid is refined less (as circlecut's
    // Python package does by default).
    let request =
        Request { threads: Threads::Fixed(1), keep_corners, on_invalid: OnInvalid::Reduce, ..Request::default() }
            .with_depth(depth);
    request.check().map_err(|e| e.to_string())?;
    if let Some(angle) = keep_corners.filter(|a| !(*a > 0.0 && *a <= 180.0)) {
        return Err(format!("keep_corners must be an angle in degrees in (0, 180], got {angle}"));
    }
    Ok(Plan { scheme: chosen, request, keep_corners })
}

/// One curve of the geometry: its points (a ring without its closing point), whether closed, and
/// how errors name it.
struct Curve {
    points: Vec<Point>,
    closed: bool,
    name: String,
}

fn collect(shape: &Shape, name: &str, curves: &mut Vec<Curve>) {
    let points = |ps: &[[f64; 2]]| ps.iter().map(|&[x, y]| Point::new(x, y)).collect::<Vec<_>>();
    match shape {
        Shape::Point(_) => {}
        Shape::LineString(line) if !line.is_empty() => {
            curves.push(Curve { points: points(line), closed: false, name: format!("{name}line") })
        }
        Shape::LineString(_) => {}
        Shape::Polygon(rings) => {
            for (k, ring) in rings.iter().enumerate() {
                let open =
                    if ring.len() > 1 && ring[0] == ring[ring.len() - 1] { &ring[..ring.len() - 1] } else { ring };
                curves.push(Curve { points: points(open), closed: true, name: format!("{name}ring {k}") });
            }
        }
        Shape::Multi(_, parts) => {
            for (k, part) in parts.iter().enumerate() {
                collect(part, &format!("{name}part {k}: "), curves);
            }
        }
    }
}

/// The geometry written as EWKB with its curves' new points, `smoothed` giving them in the order
/// `collect` found the curves; a ring closes again (its first point repeated).
fn write_smoothed<'a>(
    shape: &Shape,
    srid: Option<i32>,
    smoothed: &mut impl Iterator<Item = &'a [Point]>,
    out: &mut Writer,
) {
    let mut points = |out: &mut Writer, closes: bool| {
        let curve = smoothed.next().unwrap_or_default();
        let close = closes && !curve.is_empty();
        out.u32((curve.len() + usize::from(close)) as u32);
        out.bytes.reserve(16 * (curve.len() + usize::from(close)));
        for p in curve.iter().chain(curve.first().filter(|_| close)) {
            let mut xy = [0u8; 16];
            xy[..8].copy_from_slice(&p.x.to_le_bytes());
            xy[8..].copy_from_slice(&p.y.to_le_bytes());
            out.bytes.extend_from_slice(&xy);
        }
    };
    match shape {
        Shape::LineString(line) if !line.is_empty() => {
            out.header(wkb::LINESTRING, srid);
            points(out, false);
        }
        Shape::Polygon(rings) => {
            out.header(wkb::POLYGON, srid);
            out.u32(rings.len() as u32);
            for _ in rings {
                points(out, true);
            }
        }
        Shape::Multi(kind, parts) => {
            out.header(*kind, srid);
            out.u32(parts.len() as u32);
            for part in parts {
                write_smoothed(part, None, smoothed, out);
            }
        }
        other => out.shape(other, srid), // points and empty lines, as they were
    }
}

/// The curves smoothed as `plan` says, in one call to the core (`smooth_collection`): each curve
/// whole, or its pieces between kept corners, joined again; curves of one group (`groups`) that
/// smoothing would make cross where their input did not are refined less until they do not.
fn smooth_curves(
    curves: &[Curve],
    groups: &[u64],
    scheme: &Scheme,
    request: &Request,
) -> Result<(Vec<Point>, Vec<usize>), String> {
    let mut coords = Vec::new();
    let mut offsets = vec![0];
    for curve in curves {
        coords.extend_from_slice(&curve.points);
        offsets.push(coords.len());
    }
    let closed: Vec<bool> = curves.iter().map(|c| c.closed).collect();
    let collection = Collection {
        coords: &coords,
        offsets: &offsets,
        closed: &closed,
        groups: Some(groups),
        ..Collection::default()
    };
    let done = smooth_collection(&collection, scheme, scheme, request, &|_, _| true).map_err(|e| match e {
        Error::Curve { index, error } => format!("{}: {error}", curves[index].name),
        other => other.to_string(),
    })?;
    Ok((done.coords, done.offsets))
}

fn slices<'a>(coords: &'a [Point], offsets: &'a [usize]) -> impl Iterator<Item = &'a [Point]> {
    offsets.windows(2).map(move |w| &coords[w[0]..w[1]])
}

/// The curves of a shape end to end, in the order [`collect`] finds them, without copying each
/// or naming it: one geometry's batch, made for every row.
#[derive(Default)]
struct Batch {
    coords: Vec<Point>,
    offsets: Vec<usize>,
    closed: Vec<bool>,
}

fn gather(shape: &Shape, batch: &mut Batch) {
    if batch.offsets.is_empty() {
        batch.offsets.push(0);
    }
    let mut push = |points: &[[f64; 2]], closed: bool| {
        batch.coords.extend(points.iter().map(|&[x, y]| Point::new(x, y)));
        batch.offsets.push(batch.coords.len());
        batch.closed.push(closed);
    };
    match shape {
        Shape::LineString(line) if !line.is_empty() => push(line, false),
        Shape::Polygon(rings) => {
            for ring in rings {
                let open =
                    if ring.len() > 1 && ring[0] == ring[ring.len() - 1] { &ring[..ring.len() - 1] } else { ring };
                push(open, true);
            }
        }
        Shape::Multi(_, parts) => parts.iter().for_each(|part| gather(part, batch)),
        _ => {}
    }
}

/// Every curve of `geometry` smoothed alone (as ST_ChaikinSmoothing does), in one batch, as EWKB.
fn smooth(geometry: &Geometry, plan: &Plan) -> Result<Vec<u8>, String> {
    let mut batch = Batch::default();
    gather(&geometry.shape, &mut batch);
    // As ST_ChaikinSmoothing, without the validity check (which costs more than the smoothing):
    // `circlecut.subdivide` of each ring and line, bit for bit. Without corners to keep, the
    // batch goes straight to the kernel (`smooth_many`, as the collection would send it).
    let request = Request { on_invalid: OnInvalid::Keep, ..plan.request };
    let done = if plan.keep_corners.is_none() {
        smooth_many(&batch.coords, &batch.offsets, &batch.closed, &plan.scheme, &request, None)
            .map(|smoothed| (smoothed.coords, smoothed.offsets))
    } else {
        let collection = Collection {
            coords: &batch.coords,
            offsets: &batch.offsets,
            closed: &batch.closed,
            ..Collection::default()
        };
        smooth_collection(&collection, &plan.scheme, &plan.scheme, &request, &|_, _| true)
            .map(|smoothed| (smoothed.coords, smoothed.offsets))
    };
    let (coords, offsets) = done.map_err(|e| match e {
        Error::Curve { index, error } => {
            let mut curves = Vec::new();
            collect(&geometry.shape, "", &mut curves);
            format!("{}: {error}", curves.get(index).map_or("a curve", |c| c.name.as_str()))
        }
        other => other.to_string(),
    })?;
    let mut out = Writer { bytes: Vec::with_capacity(16 * coords.len() + 9 + 8 * offsets.len() + 64) };
    write_smoothed(&geometry.shape, geometry.srid, &mut slices(&coords, &offsets), &mut out);
    Ok(out.bytes)
}

/// The geometries of a coverage smoothed together: every border that two or more of their rings
/// and lines share is smoothed once, between the junctions where the sharing starts and stops, so
/// that it stays shared bit for bit; a curve that shares nothing is smoothed alone.
fn smooth_coverage(geometries: &[Option<Geometry>], plan: &Plan) -> Result<Vec<Option<Vec<u8>>>, String> {
    let mut curves = Vec::new();
    let mut rows = Vec::new();
    for (row, geometry) in geometries.iter().enumerate() {
        if let Some(geometry) = geometry {
            collect(&geometry.shape, &format!("row {}: ", row + 1), &mut curves);
            rows.resize(curves.len(), row as u64);
        }
    }
    let mut coords = Vec::new();
    let mut offsets = vec![0];
    for curve in &curves {
        coords.extend_from_slice(&curve.points);
        offsets.push(coords.len());
    }
    let closed: Vec<bool> = curves.iter().map(|c| c.closed).collect();
    let graph = borders(&coords, &offsets, &closed).map_err(|e| e.to_string())?;
    let border_curves: Vec<Curve> = (0..graph.closed.len())
        .map(|k| Curve {
            points: graph.coords[graph.offsets[k]..graph.offsets[k + 1]].to_vec(),
            closed: graph.closed[k],
            name: format!("border {k}"),
        })
        .collect();
    // No border may come to cross another: they are the rings of the whole coverage.
    let (flat, cuts) = smooth_curves(&border_curves, &vec![0; border_curves.len()], &plan.scheme, &plan.request)?;
    let (points, rebuilt) = graph.rebuild(&flat, &cuts, &closed).map_err(|e| e.to_string())?;
    let outside: Vec<usize> = (0..curves.len()).filter(|&i| !graph.in_graph[i]).collect();
    let alone: Vec<Curve> = outside
        .iter()
        .map(|&i| Curve { points: curves[i].points.clone(), closed: curves[i].closed, name: curves[i].name.clone() })
        .collect();
    let alone_rows: Vec<u64> = outside.iter().map(|&i| rows[i]).collect();
    let (alone_coords, alone_offsets) = smooth_curves(&alone, &alone_rows, &plan.scheme, &plan.request)?;
    let mut alone_smoothed = slices(&alone_coords, &alone_offsets);
    let each: Vec<&[Point]> = (0..curves.len())
        .map(|i| {
            if graph.in_graph[i] {
                &points[rebuilt[i]..rebuilt[i + 1]]
            } else {
                alone_smoothed.next().unwrap_or_default()
            }
        })
        .collect();
    let mut each = each.into_iter();
    Ok(geometries
        .iter()
        .map(|g| {
            g.as_ref().map(|g| {
                let mut out = Writer::default();
                write_smoothed(&g.shape, g.srid, &mut each, &mut out);
                out.bytes
            })
        })
        .collect())
}

/// The geometry (EWKB) with every line and ring smoothed; the user-facing `circlecut_smooth` takes
/// and returns `geometry` through this.
#[pg_extern(immutable, parallel_safe)]
fn circlecut_smooth_ewkb(
    ewkb: Option<&[u8]>,
    scheme: Option<&str>,
    levels: Option<i32>,
    tolerance: Option<f64>,
    keep_corners: Option<f64>,
    params: Option<JsonB>,
) -> Option<Vec<u8>> {
    let ewkb = ewkb?;
    let result = plan(scheme.unwrap_or("lian4"), levels, tolerance, keep_corners, params).and_then(|plan| {
        let geometry = wkb::read(ewkb).map_err(|e| format!("the geometry {e}"))?;
        smooth(&geometry, &plan)
    });
    match result {
        Ok(ewkb) => Some(ewkb),
        Err(message) => refuse(format!("circlecut_smooth: {message}")),
    }
}

/// The geometry (EWKB) with every line and ring as arcs within `tolerance` of the scheme's limit
/// curve; the user-facing `circlecut_arcs` takes and returns `geometry` through this.
#[pg_extern(immutable, parallel_safe)]
fn circlecut_arcs_ewkb(
    ewkb: Option<&[u8]>,
    tolerance: Option<f64>,
    scheme: Option<&str>,
    keep_corners: Option<f64>,
    params: Option<JsonB>,
) -> Option<Vec<u8>> {
    let ewkb = ewkb?;
    let Some(tolerance) = tolerance else {
        refuse("circlecut_arcs: arcs need a tolerance: the distance they may keep from the limit curve".into())
    };
    let result = plan(scheme.unwrap_or("lian4"), None, Some(tolerance), keep_corners, params).and_then(|plan| {
        let geometry = wkb::read(ewkb).map_err(|e| format!("the geometry {e}"))?;
        arcs::arcs(&geometry, &plan.scheme, tolerance, plan.keep_corners)
    });
    result.unwrap_or_else(|message| refuse(format!("circlecut_arcs: {message}"))).into()
}

/// The built-in schemes: the registry the Python package, the CLI and the editor show.
#[pg_extern(immutable, parallel_safe)]
fn circlecut_schemes() -> TableIterator<
    'static,
    (
        name!(name, String),
        name!(summary, String),
        name!(linear, bool),
        name!(interpolating, bool),
        name!(preserves, String),
        name!(params, JsonB),
    ),
> {
    let rows = registry().iter().map(|info| {
        let params = info
            .params
            .iter()
            .map(|p| {
                (p.name.to_string(), serde_json::json!({"default": p.default, "range": p.range.text, "doc": p.doc}))
            })
            .collect::<serde_json::Map<_, _>>();
        (
            info.name.to_string(),
            info.summary.to_string(),
            info.is_linear(),
            info.interpolating,
            info.preserves.as_str().to_string(),
            JsonB(serde_json::Value::Object(params)),
        )
    });
    TableIterator::new(rows.collect::<Vec<_>>())
}

pgrx::extension_sql!(
    r#"
CREATE FUNCTION circlecut_smooth(
    geom geometry,
    scheme text DEFAULT 'lian4',
    levels int DEFAULT NULL,
    tolerance float8 DEFAULT NULL,
    keep_corners float8 DEFAULT NULL,
    params jsonb DEFAULT NULL
) RETURNS geometry
LANGUAGE sql IMMUTABLE PARALLEL SAFE
AS $$ SELECT ST_GeomFromEWKB(circlecut_smooth_ewkb(ST_AsEWKB(geom), scheme, levels, tolerance, keep_corners, params)) $$;
COMMENT ON FUNCTION circlecut_smooth(geometry, text, int, float8, float8, jsonb) IS
    'Every line and ring of geom smoothed by a circlecut scheme (lian4 by default): levels, or a tolerance to the limit curve; corners turning by keep_corners degrees or more stay sharp.';
"#,
    name = "circlecut_smooth",
    requires = [circlecut_smooth_ewkb]
);

pgrx::extension_sql!(
    r#"
CREATE FUNCTION circlecut_arcs(
    geom geometry,
    tolerance float8,
    scheme text DEFAULT 'lian4',
    keep_corners float8 DEFAULT NULL,
    params jsonb DEFAULT NULL
) RETURNS geometry
LANGUAGE sql IMMUTABLE PARALLEL SAFE
AS $$ SELECT ST_GeomFromEWKB(circlecut_arcs_ewkb(ST_AsEWKB(geom), tolerance, scheme, keep_corners, params)) $$;
COMMENT ON FUNCTION circlecut_arcs(geometry, float8, text, float8, jsonb) IS
    'The limit curve of every line and ring of geom as circular arcs and segments within tolerance of it: CIRCULARSTRING, COMPOUNDCURVE, CURVEPOLYGON, MULTICURVE, MULTISURFACE.';
"#,
    name = "circlecut_arcs",
    requires = [circlecut_arcs_ewkb]
);
