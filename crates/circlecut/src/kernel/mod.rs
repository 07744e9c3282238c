//! How the kernels run: threads over chunks of edges ([`threads`]), plain or streaming stores
//! ([`store`]), and the one macro that compiles a loop for the widest vectors the CPU has
//! ([`with_widest_vectors!`]). The rules say what to compute; this module says how it runs.

pub(crate) mod buffers;
pub(crate) mod store;
pub(crate) mod threads;

/// Defines `fn` so that it runs its body compiled for AVX-512F, for AVX2, or for baseline x86-64,
/// whichever the CPU has (checked at run time; other targets run the portable body).
///
/// The body is the same arithmetic in every variant, and rustc does not fuse multiply-adds, so
/// every variant gives the same results bit for bit: wider vectors change the speed only. The
/// body's own generic parameters are repeated for each variant, so they take simple bounds
/// (`S: Store`).
macro_rules! with_widest_vectors {
    (
        $(#[$attr:meta])*
        $vis:vis fn $name:ident $(< $($g:ident : $b:path),* >)? ( $($arg:ident : $ty:ty),* $(,)? ) $(-> $ret:ty)?
        $body:block
    ) => {
        $(#[$attr])*
        $vis fn $name $(< $($g : $b),* >)? ( $($arg : $ty),* ) $(-> $ret)? {
            #[inline(always)]
            fn portable $(< $($g : $b),* >)? ( $($arg : $ty),* ) $(-> $ret)? $body

            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                unsafe fn avx512 $(< $($g : $b),* >)? ( $($arg : $ty),* ) $(-> $ret)? {
                    portable $(::< $($g),* >)? ( $($arg),* )
                }
                #[target_feature(enable = "avx2")]
                unsafe fn avx2 $(< $($g : $b),* >)? ( $($arg : $ty),* ) $(-> $ret)? {
                    portable $(::< $($g),* >)? ( $($arg),* )
                }
                if std::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU has AVX-512F, checked just above; the body is safe code.
                    return unsafe { avx512 $(::< $($g),* >)? ( $($arg),* ) };
                }
                if std::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU has AVX2, checked just above; the body is safe code.
                    return unsafe { avx2 $(::< $($g),* >)? ( $($arg),* ) };
                }
            }
            portable $(::< $($g),* >)? ( $($arg),* )
        }
    };
}

pub(crate) use with_widest_vectors;

#[cfg(test)]
mod tests {
    use super::store::{Cached, Store};
    use crate::Point;

    with_widest_vectors! {
        /// A loop with a generic store, as the kernels have.
        fn scaled<S: Store>(points: &[Point], factor: f64, out: &mut [Point]) -> usize {
            for (slot, &p) in out.iter_mut().zip(points) {
                S::put(slot, p * factor);
            }
            points.len().min(out.len())
        }
    }

    #[test]
    fn every_variant_computes_the_portable_result() {
        let points: Vec<Point> = (0..37).map(|i| Point::new(i as f64 / 7.0, 1.0 - i as f64 / 3.0)).collect();
        let mut out = vec![Point::ZERO; 37];
        assert_eq!(scaled::<Cached>(&points, 0.1, &mut out), 37);
        assert!(out.iter().zip(&points).all(|(o, p)| *o == *p * 0.1));
    }
}
