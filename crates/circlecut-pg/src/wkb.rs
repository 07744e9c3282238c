//! Extended well-known binary (what PostGIS's `ST_AsEWKB` writes and `ST_GeomFromEWKB` reads) for the
//! geometry types circlecut smooths: (Multi)LineString, (Multi)Polygon and collections of them;
//! points pass through. Every length is checked against the bytes left, so a bad or truncated value is
//! an error naming the byte, never a read past the end.

/// The geometry types of WKB, ISO numbering.
pub const POINT: u32 = 1;
pub const LINESTRING: u32 = 2;
pub const POLYGON: u32 = 3;
pub const MULTIPOINT: u32 = 4;
pub const MULTILINESTRING: u32 = 5;
pub const MULTIPOLYGON: u32 = 6;
pub const COLLECTION: u32 = 7;
/// The curve types, CircularString to MultiSurface: not smoothed.
pub const CIRCULARSTRING: u32 = 8;
pub const MULTISURFACE: u32 = 12;

const EWKB_Z: u32 = 0x8000_0000;
const EWKB_M: u32 = 0x4000_0000;
const EWKB_SRID: u32 = 0x2000_0000;

/// A geometry as read: its SRID (on the outermost geometry only) and its shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    pub srid: Option<i32>,
    pub shape: Shape,
}

/// The shapes, each ring or line as `[x, y]` pairs; a polygon's rings close (the last repeats the first).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Point(Option<[f64; 2]>),
    LineString(Vec<[f64; 2]>),
    Polygon(Vec<Vec<[f64; 2]>>),
    Multi(u32, Vec<Shape>),
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| format!("WKB ends at byte {} inside a value", self.bytes.len()))?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    fn u32(&mut self, little: bool) -> Result<u32, String> {
        let b: [u8; 4] = self.take(4)?.try_into().map_err(|_| "WKB: short integer".to_string())?;
        Ok(if little { u32::from_le_bytes(b) } else { u32::from_be_bytes(b) })
    }

    fn f64(&mut self, little: bool) -> Result<f64, String> {
        let b: [u8; 8] = self.take(8)?.try_into().map_err(|_| "WKB: short number".to_string())?;
        Ok(if little { f64::from_le_bytes(b) } else { f64::from_be_bytes(b) })
    }

    /// A count of items of at least `size` bytes each, refused when the bytes left cannot hold it.
    fn count(&mut self, little: bool, size: usize) -> Result<usize, String> {
        let at = self.at;
        let n = self.u32(little)? as usize;
        if n.saturating_mul(size) > self.bytes.len() - self.at {
            return Err(format!("WKB byte {at}: a count of {n} is more than the value holds"));
        }
        Ok(n)
    }

    fn points(&mut self, little: bool) -> Result<Vec<[f64; 2]>, String> {
        let n = self.count(little, 16)?;
        (0..n).map(|_| Ok([self.f64(little)?, self.f64(little)?])).collect()
    }
}

/// Reads one EWKB geometry; every byte must belong to it.
pub fn read(bytes: &[u8]) -> Result<Geometry, String> {
    let mut reader = Reader { bytes, at: 0 };
    let geometry = read_geometry(&mut reader, true)?;
    if reader.at != bytes.len() {
        return Err(format!("WKB has {} bytes after the geometry", bytes.len() - reader.at));
    }
    Ok(geometry)
}

fn read_geometry(reader: &mut Reader<'_>, outer: bool) -> Result<Geometry, String> {
    let start = reader.at;
    let little = match reader.take(1)?[0] {
        0 => false,
        1 => true,
        other => return Err(format!("WKB byte {start}: byte order {other} is neither 0 nor 1")),
    };
    let raw = reader.u32(little)?;
    if raw & (EWKB_Z | EWKB_M) != 0 || (1000..4000).contains(&(raw & 0xffff)) {
        return Err("has z or m coordinates; circlecut smooths 2-D curves (drop them first, e.g. ST_Force2D)".into());
    }
    let srid = if raw & EWKB_SRID != 0 { Some(reader.u32(little)? as i32) } else { None };
    if srid.is_some() && !outer {
        return Err(format!("WKB byte {start}: an SRID inside a collection"));
    }
    let kind = raw & 0xffff;
    let shape = match kind {
        POINT => {
            let p = [reader.f64(little)?, reader.f64(little)?];
            Shape::Point(if p[0].is_nan() && p[1].is_nan() { None } else { Some(p) })
        }
        LINESTRING => Shape::LineString(reader.points(little)?),
        POLYGON => {
            let rings = reader.count(little, 4)?;
            Shape::Polygon((0..rings).map(|_| reader.points(little)).collect::<Result<_, _>>()?)
        }
        MULTIPOINT | MULTILINESTRING | MULTIPOLYGON | COLLECTION => {
            let parts = reader.count(little, 9)?;
            let parts = (0..parts).map(|_| read_geometry(reader, false).map(|g| g.shape)).collect::<Result<_, _>>()?;
            Shape::Multi(kind, parts)
        }
        CIRCULARSTRING..=MULTISURFACE => {
            return Err("is a curved geometry; smooth its linear form (ST_CurveToLine) instead".into());
        }
        other => return Err(format!("WKB byte {start}: unknown geometry type {other}")),
    };
    Ok(Geometry { srid, shape })
}

/// Writes EWKB, little-endian, with the SRID when there is one.
#[derive(Default)]
pub struct Writer {
    pub bytes: Vec<u8>,
}

impl Writer {
    pub fn header(&mut self, kind: u32, srid: Option<i32>) {
        self.bytes.push(1);
        match srid {
            Some(srid) => {
                self.u32(kind | EWKB_SRID);
                self.u32(srid as u32);
            }
            None => self.u32(kind),
        }
    }

    pub fn u32(&mut self, value: u32) {
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    pub fn points(&mut self, points: &[[f64; 2]]) {
        self.u32(points.len() as u32);
        for p in points {
            self.bytes.extend_from_slice(&p[0].to_le_bytes());
            self.bytes.extend_from_slice(&p[1].to_le_bytes());
        }
    }

    pub fn shape(&mut self, shape: &Shape, srid: Option<i32>) {
        match shape {
            Shape::Point(p) => {
                self.header(POINT, srid);
                let [x, y] = p.unwrap_or([f64::NAN, f64::NAN]);
                self.bytes.extend_from_slice(&x.to_le_bytes());
                self.bytes.extend_from_slice(&y.to_le_bytes());
            }
            Shape::LineString(points) => {
                self.header(LINESTRING, srid);
                self.points(points);
            }
            Shape::Polygon(rings) => {
                self.header(POLYGON, srid);
                self.u32(rings.len() as u32);
                for ring in rings {
                    self.points(ring);
                }
            }
            Shape::Multi(kind, parts) => {
                self.header(*kind, srid);
                self.u32(parts.len() as u32);
                for part in parts {
                    self.shape(part, None);
                }
            }
        }
    }
}
