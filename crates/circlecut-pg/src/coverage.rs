//! `circlecut_smooth_coverage(geom, ...) OVER (...)`: a window function in the manner of PostGIS's
//! `ST_CoverageSimplify`. On a partition's first row it reads every row's geometry, smooths them
//! together (shared borders once, so they stay shared bit for bit), and keeps the results in the
//! partition's memory; each row then returns its own.

use std::ffi::{c_void, CStr};

use pgrx::pg_sys;
use pgrx::prelude::*;
use pgrx::JsonB;

use crate::wkb;

// PostgreSQL's window API (utils/windowapi.h), which pgrx does not bind.
extern "C-unwind" {
    fn WinGetPartitionLocalMemory(winobj: *mut c_void, sz: usize) -> *mut c_void;
    fn WinGetCurrentPosition(winobj: *mut c_void) -> i64;
    fn WinGetPartitionRowCount(winobj: *mut c_void) -> i64;
    fn WinGetFuncArgInPartition(
        winobj: *mut c_void,
        argno: i32,
        relpos: i32,
        seektype: i32,
        set_mark: bool,
        isnull: *mut bool,
        isout: *mut bool,
    ) -> pg_sys::Datum;
    fn WinGetFuncArgCurrent(winobj: *mut c_void, argno: i32, isnull: *mut bool) -> pg_sys::Datum;
}

/// `WINDOW_SEEK_HEAD`: a row position counted from the partition's first row.
const SEEK_HEAD: i32 = 1;

/// The OID of a PostGIS function by its signature, e.g. `st_asewkb(geometry)`.
unsafe fn function(signature: &CStr) -> pg_sys::Oid {
    // SAFETY: regprocedurein takes a C string datum and raises a PostgreSQL error when the function
    // does not exist (PostGIS missing from the search path).
    let oid = unsafe {
        pgrx::direct_function_call::<pg_sys::Oid>(pg_sys::regprocedurein, &[Some(signature.as_ptr().into())])
    };
    oid.unwrap_or(pg_sys::InvalidOid)
}

/// The fmgr record of `circlecut_smooth_coverage_window` (PG_FUNCTION_INFO_V1).
#[unsafe(no_mangle)]
#[doc(hidden)]
pub extern "C" fn pg_finfo_circlecut_smooth_coverage_window() -> &'static pg_sys::Pg_finfo_record {
    const V1: pg_sys::Pg_finfo_record = pg_sys::Pg_finfo_record { api_version: 1 };
    &V1
}

/// The results of a partition, as kept in its memory: the whole length, the row count, each row's
/// byte range (the start is `u64::MAX` for a NULL), then the EWKB of every row one after another.
fn pack(results: &[Option<Vec<u8>>]) -> Vec<u8> {
    let data: usize = results.iter().flatten().map(Vec::len).sum();
    let total = 8 * (2 + 2 * results.len()) + data;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(&(total as u64).to_le_bytes());
    out.extend_from_slice(&(results.len() as u64).to_le_bytes());
    let mut at = 0u64;
    for result in results {
        let (start, len) = result.as_ref().map_or((u64::MAX, 0), |b| (at, b.len() as u64));
        out.extend_from_slice(&start.to_le_bytes());
        out.extend_from_slice(&len.to_le_bytes());
        at += len;
    }
    for bytes in results.iter().flatten() {
        out.extend_from_slice(bytes);
    }
    out
}

fn word(packed: &[u8], k: usize) -> u64 {
    u64::from_le_bytes(packed[8 * k..8 * k + 8].try_into().unwrap_or([0; 8]))
}

/// Row `row`'s EWKB from a packed partition (None: NULL).
fn unpack(packed: &[u8], row: usize) -> Option<&[u8]> {
    let rows = word(packed, 1) as usize;
    let (start, len) = (word(packed, 2 + 2 * row), word(packed, 3 + 2 * row));
    if start == u64::MAX {
        return None;
    }
    let data = 8 * (2 + 2 * rows);
    Some(&packed[data + start as usize..data + (start + len) as usize])
}

/// The window function itself.
///
/// # Safety
/// Called by PostgreSQL's executor as a window function: `fcinfo` is valid and its context is the
/// window object.
#[unsafe(no_mangle)]
#[pg_guard]
pub unsafe extern "C-unwind" fn circlecut_smooth_coverage_window(fcinfo: pg_sys::FunctionCallInfo) -> pg_sys::Datum {
    // SAFETY: a window function's context is its WindowObject (PG_WINDOW_OBJECT()).
    let winobj = unsafe { (*fcinfo).context } as *mut c_void;
    // SAFETY: the window API, called with the executor's own window object.
    let (position, rows) = unsafe { (WinGetCurrentPosition(winobj), WinGetPartitionRowCount(winobj)) };
    let as_ewkb = unsafe { function(c"st_asewkb(geometry)") };
    let from_ewkb = unsafe { function(c"st_geomfromewkb(bytea)") };
    let memory = if position == 0 {
        // The partition's first row: every row's geometry, smoothed together, packed into the
        // partition's memory (allocated here, at its final size, by this first call).
        let mut geometries = Vec::with_capacity(rows as usize);
        for row in 0..rows {
            let (mut isnull, mut isout) = (false, false);
            // SAFETY: argument 0 of a row inside the partition.
            let datum =
                unsafe { WinGetFuncArgInPartition(winobj, 0, row as i32, SEEK_HEAD, false, &mut isnull, &mut isout) };
            if isnull || isout {
                geometries.push(None);
                continue;
            }
            // SAFETY: st_asewkb takes the geometry datum and returns a bytea datum.
            let ewkb = unsafe { pg_sys::OidFunctionCall1Coll(as_ewkb, pg_sys::InvalidOid, datum) };
            // SAFETY: a non-NULL bytea datum.
            let bytes = unsafe { Vec::<u8>::from_datum(ewkb, false) }.unwrap_or_default();
            match wkb::read(&bytes) {
                Ok(geometry) => geometries.push(Some(geometry)),
                Err(e) => crate::refuse(format!("circlecut_smooth_coverage: row {}: the geometry {e}", row + 1)),
            }
        }
        // The settings are the first row's (the same for every row of a partition, as for
        // ST_CoverageSimplify's tolerance).
        let argument = |k: i32| {
            let mut isnull = false;
            // SAFETY: argument k of the current row.
            let datum = unsafe { WinGetFuncArgCurrent(winobj, k, &mut isnull) };
            (datum, isnull)
        };
        let text = |k| {
            let (d, n) = argument(k);
            // SAFETY: a text argument.
            unsafe { String::from_datum(d, n) }
        };
        let (levels, tolerance, keep_corners, params) = {
            let (l, ln) = argument(2);
            let (t, tn) = argument(3);
            let (c, cn) = argument(4);
            let (p, pn) = argument(5);
            // SAFETY: arguments of the declared types: int, float8, float8, jsonb.
            unsafe {
                (i32::from_datum(l, ln), f64::from_datum(t, tn), f64::from_datum(c, cn), JsonB::from_datum(p, pn))
            }
        };
        let scheme = text(1).unwrap_or_else(|| "lian4".into());
        let results = crate::plan(&scheme, levels, tolerance, keep_corners, params)
            .and_then(|plan| crate::smooth_coverage(&geometries, &plan))
            .unwrap_or_else(|message| crate::refuse(format!("circlecut_smooth_coverage: {message}")));
        let packed = pack(&results);
        // SAFETY: the first call in the partition allocates `packed.len()` bytes in its memory.
        let memory = unsafe { WinGetPartitionLocalMemory(winobj, packed.len()) } as *mut u8;
        // SAFETY: `memory` holds `packed.len()` bytes, which nothing else uses.
        unsafe { std::ptr::copy_nonoverlapping(packed.as_ptr(), memory, packed.len()) };
        memory
    } else {
        // SAFETY: allocated on the partition's first row; later calls return the same memory.
        unsafe { WinGetPartitionLocalMemory(winobj, 0) as *mut u8 }
    };
    // SAFETY: the packed results start with their whole length, written above.
    let packed = unsafe {
        let total = u64::from_le_bytes(std::slice::from_raw_parts(memory, 8).try_into().unwrap_or([0; 8]));
        std::slice::from_raw_parts(memory, total as usize)
    };
    match unpack(packed, position as usize) {
        None => {
            // SAFETY: the call's own null flag.
            unsafe { (*fcinfo).isnull = true };
            pg_sys::Datum::from(0usize)
        }
        Some(bytes) => {
            let bytea = pgrx::varlena::rust_byte_slice_to_bytea(bytes).into_pg();
            // SAFETY: st_geomfromewkb takes a bytea datum and returns the geometry datum.
            unsafe { pg_sys::OidFunctionCall1Coll(from_ewkb, pg_sys::InvalidOid, pg_sys::Datum::from(bytea)) }
        }
    }
}

pgrx::extension_sql!(
    r#"
CREATE FUNCTION circlecut_smooth_coverage(
    geom geometry,
    scheme text DEFAULT 'lian4',
    levels int DEFAULT NULL,
    tolerance float8 DEFAULT NULL,
    keep_corners float8 DEFAULT NULL,
    params jsonb DEFAULT NULL
) RETURNS geometry
WINDOW IMMUTABLE PARALLEL SAFE
LANGUAGE c AS 'MODULE_PATHNAME', 'circlecut_smooth_coverage_window';
COMMENT ON FUNCTION circlecut_smooth_coverage(geometry, text, int, float8, float8, jsonb) IS
    'A window function: the geometries of the window smoothed together, every shared border once, so that it stays shared.';
"#,
    name = "circlecut_smooth_coverage"
);
