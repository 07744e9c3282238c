//! The memory a call fills: fresh zeroed buffers for outputs, and the two level buffers ([`Scratch`]).
//!
//! Every allocation that grows with the input or the output is fallible: a refused allocation is
//! [`Error::Allocation`], never an abort of the process.

use std::alloc::{alloc_zeroed, Layout};

use crate::error::Error;
use crate::Point;

/// A type of float64 fields only, of non-zero size, for which all-zero bytes are a valid value.
///
/// # Safety
/// An implementor must be inhabited by the all-zero bit pattern (every field a float64 or such a type)
/// and must not be zero-sized.
pub(crate) unsafe trait Zeroable: Sized {}

// SAFETY: a Point is two f64 (repr(C), 16 bytes); all-zero bytes are (0.0, 0.0).
unsafe impl Zeroable for Point {}

/// `n` zero values (points, or pairs) from freshly zeroed memory: large buffers come straight from
/// the system's zero pages, so nothing is written until the kernels write it. [`Error::Allocation`]
/// when refused.
pub(crate) fn try_zeroed<T: Zeroable>(n: usize) -> Result<Vec<T>, Error> {
    if n == 0 {
        return Ok(Vec::new());
    }
    let layout = Layout::array::<T>(n).map_err(|_| Error::Allocation { points: n })?;
    // SAFETY: the layout has a non-zero size (n > 0 and T is not zero-sized, as Zeroable requires).
    let ptr = unsafe { alloc_zeroed(layout) }.cast::<T>();
    if ptr.is_null() {
        return Err(Error::Allocation { points: n });
    }
    // SAFETY: `ptr` was allocated by the global allocator with the layout of `n` values of T, so a Vec
    // of capacity `n` may own and free it; all-zero bytes are a valid T (Zeroable), so all `n`
    // elements are initialised.
    let values = unsafe { Vec::from_raw_parts(ptr, n, n) };
    huge_pages(&values);
    Ok(values)
}

/// [`try_zeroed`] for tests, which may panic.
#[cfg(test)]
pub(crate) fn zeroed(n: usize) -> Vec<Point> {
    try_zeroed::<Point>(n).unwrap()
}

/// A vector of `len` points that may hold `len` more without reallocating: reserved fallibly.
pub(crate) fn try_with_capacity(len: usize) -> Result<Vec<Point>, Error> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| Error::Allocation { points: len })?;
    Ok(v)
}

/// Asks Linux to back a large fresh buffer with 2 MiB pages (transparent huge pages, which this
/// kernel grants on request). The first write to fresh memory faults page by page, and with 4 KiB
/// pages those faults, not the arithmetic, bound a level: measured here, first touch runs at about
/// 1.9 GB/s with 4 KiB pages and 4 GB/s with huge pages. Advice only: if refused, nothing changes.
#[cfg(target_os = "linux")]
fn huge_pages<T>(buffer: &[T]) {
    const MADV_HUGEPAGE: i32 = 14;
    const PAGE: usize = 4096;
    extern "C" {
        fn madvise(addr: *mut std::ffi::c_void, len: usize, advice: i32) -> i32;
    }
    let bytes = std::mem::size_of_val(buffer);
    if bytes < 4 << 20 {
        return;
    }
    let start = (buffer.as_ptr() as usize).div_ceil(PAGE) * PAGE;
    let end = (buffer.as_ptr() as usize + bytes) / PAGE * PAGE;
    // SAFETY: madvise only advises the kernel about pages inside this buffer, which we own; with
    // MADV_HUGEPAGE it changes neither their contents nor their validity, and its result is not needed.
    unsafe {
        madvise(start as *mut std::ffi::c_void, end - start, MADV_HUGEPAGE);
    }
}

#[cfg(not(target_os = "linux"))]
fn huge_pages<T>(_buffer: &[T]) {}

/// The two level buffers. A single curve allocates them fresh (zeroed, huge pages) and frees the
/// spare one before its last level; a batch keeps one pair per thread for all of its curves.
#[derive(Default)]
pub(crate) struct Scratch {
    pub ext: Vec<Point>,
    pub spare: Vec<Point>,
    /// Kept from curve to curve (a batch): never freed early, never streamed into.
    pub reuse: bool,
}

impl Scratch {
    pub(crate) fn fresh(len: usize, levels: usize) -> Result<Scratch, Error> {
        let spare = if levels > 1 { try_zeroed(len)? } else { Vec::new() };
        Ok(Scratch { ext: try_zeroed(len)?, spare, reuse: false })
    }

    pub(crate) fn reused() -> Scratch {
        Scratch { reuse: true, ..Scratch::default() }
    }

    /// Both buffers at least `len` points long.
    pub(crate) fn ensure(&mut self, len: usize) -> Result<(), Error> {
        for buffer in [&mut self.ext, &mut self.spare] {
            if buffer.len() < len {
                buffer.try_reserve_exact(len - buffer.len()).map_err(|_| Error::Allocation { points: len })?;
                buffer.resize(len, Point::ZERO);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeroed_points_are_zero_and_refusals_are_errors() {
        let z = zeroed(1000);
        assert_eq!(z.len(), 1000);
        assert!(z.iter().all(|&p| p == Point::ZERO));
        assert!(try_zeroed::<Point>(0).unwrap().is_empty());
        // More than the address space: refused by the layout, not by an abort.
        assert_eq!(try_zeroed::<Point>(usize::MAX / 8).unwrap_err(), Error::Allocation { points: usize::MAX / 8 });
        assert!(try_with_capacity(usize::MAX / 8).is_err());
        assert!(Scratch::reused().ensure(usize::MAX / 8).is_err());
    }
}
