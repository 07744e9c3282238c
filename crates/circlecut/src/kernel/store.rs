//! How a kernel stores its points: plain stores, or streaming (non-temporal) stores that write
//! around the caches.
//!
//! Why: a level whose output is far larger than the caches gains nothing from caching it, and a
//! plain store first reads the line it writes (for ownership), so every output byte crosses the
//! memory bus twice. Measured on this kind of machine (`make bench`, `bench/sol.c`): one Chaikin level
//! over a 1M-point ring runs at 460 M points/s with plain stores and 1013 M/s streaming.

use crate::Point;

/// A call's final level is streamed when it has at least this many bytes; smaller ones stay in the
/// cache for the caller. Intermediate levels are not streamed (the next level reads them at once, from
/// a cache that may hold them), nor are a batch's many small curves: measured with `make bench`'s
/// workload (b), streaming them was no faster for chaikin and 10% slower for lian4.
pub(crate) const STREAM_MIN_BYTES: usize = 8 << 20;

/// Where a kernel's points go.
pub(crate) trait Store {
    fn put(slot: &mut Point, p: Point);
}

/// Plain stores.
pub(crate) struct Cached;

/// Streaming stores on x86-64 (16-byte aligned slots, see [`should_stream`]); plain ones elsewhere.
pub(crate) struct Streaming;

impl Store for Cached {
    #[inline(always)]
    fn put(slot: &mut Point, p: Point) {
        *slot = p;
    }
}

impl Store for Streaming {
    #[inline(always)]
    fn put(slot: &mut Point, p: Point) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `slot` is a valid, exclusive, 16-byte aligned place for one Point (two f64, x
        // first), which `should_stream` checked for the whole buffer: every Point of a buffer that
        // starts on 16 bytes does, Point being 16 bytes. SSE2 is part of x86-64.
        unsafe {
            use std::arch::x86_64::{_mm_set_pd, _mm_stream_pd};
            _mm_stream_pd((slot as *mut Point).cast::<f64>(), _mm_set_pd(p.y, p.x));
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            *slot = p;
        }
    }
}

/// Whether a level should stream into `out`: large enough, and aligned for streaming stores.
pub(crate) fn should_stream(out: &[Point]) -> bool {
    cfg!(target_arch = "x86_64") && std::mem::size_of_val(out) >= STREAM_MIN_BYTES && (out.as_ptr() as usize) % 16 == 0
}

/// Orders this thread's streaming stores before anything it does next (handing its chunk back to
/// the thread that joins it, or returning to the caller).
#[inline]
pub(crate) fn fence() {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: sfence has no preconditions; SSE is part of x86-64.
    unsafe {
        std::arch::x86_64::_mm_sfence();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_stores_write_the_same_point() {
        let mut points = crate::kernel::buffers::zeroed(STREAM_MIN_BYTES / 16);
        let stream = should_stream(&points);
        for (i, slot) in points.iter_mut().enumerate().take(1000) {
            let p = Point::new(i as f64, -0.5 * i as f64);
            if stream {
                Streaming::put(slot, p)
            } else {
                Cached::put(slot, p)
            }
        }
        fence();
        assert!(points.iter().take(1000).enumerate().all(|(i, p)| *p == Point::new(i as f64, -0.5 * i as f64)));
        assert!(!should_stream(&points[..4]), "small outputs stay cached");
        // Of two views 8 bytes apart, one is misaligned for streaming stores, and is not streamed.
        let flat = vec![0.0f64; 2 * (STREAM_MIN_BYTES / 16) + 2];
        let (a, b) =
            (crate::as_points(&flat[..flat.len() - 2]).unwrap(), crate::as_points(&flat[1..flat.len() - 1]).unwrap());
        assert_ne!(should_stream(a), should_stream(b));
    }
}
