//! Threads: one level's edges split into chunks that rayon runs side by side, for levels large
//! enough to pay for it. Each chunk runs the same code a single thread would, so the result is the
//! same bit for bit, whatever the number of threads.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use rayon::prelude::*;

use crate::store::fence;
use crate::Point;

/// Levels with fewer output points than this run on one thread: below it, handing work to other
/// threads costs more than it saves (measured with `make bench`).
pub const PARALLEL_MIN_POINTS: usize = 1 << 16;

/// How many threads a call may use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Threads {
    /// Every core (rayon's global pool), for levels of at least [`PARALLEL_MIN_POINTS`] points.
    #[default]
    Auto,
    /// Exactly this many (1: never leave the calling thread).
    Fixed(usize),
}

impl Threads {
    /// Runs `work` where the kernels' parallel loops use this many threads.
    pub(crate) fn install<T: Send>(self, work: impl FnOnce(bool) -> T + Send) -> T {
        match self {
            Threads::Auto => work(true),
            Threads::Fixed(0 | 1) => work(false),
            Threads::Fixed(n) => match pool(n) {
                Some(pool) => pool.install(|| work(true)),
                // No threads to be had: the same work on the calling thread.
                None => work(false),
            },
        }
    }
}

fn pool(threads: usize) -> Option<Arc<rayon::ThreadPool>> {
    static POOLS: OnceLock<Mutex<HashMap<usize, Option<Arc<rayon::ThreadPool>>>>> = OnceLock::new();
    let mut pools = POOLS.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    pools
        .entry(threads)
        .or_insert_with(|| rayon::ThreadPoolBuilder::new().num_threads(threads).build().ok().map(Arc::new))
        .clone()
}

/// Calls `body(first_edge, end_edge, out)` over edges `0..n_edges`, each owning `per_edge` points of
/// `out`, split across threads when `parallel` and the level is large.
pub(crate) fn for_edges<F>(n_edges: usize, per_edge: usize, out: &mut [Point], parallel: bool, fenced: bool, body: F)
where
    F: Fn(usize, usize, &mut [Point]) + Sync,
{
    let threads = rayon::current_num_threads();
    if !parallel || threads < 2 || n_edges * per_edge < PARALLEL_MIN_POINTS {
        body(0, n_edges, out);
        if fenced {
            fence();
        }
        return;
    }
    let chunk = (n_edges / (4 * threads)).max(4096);
    out.par_chunks_mut(chunk * per_edge).enumerate().for_each(|(c, part)| {
        let start = c * chunk;
        body(start, start + part.len() / per_edge, part);
        if fenced {
            fence(); // a chunk's streaming stores land before the join hands its part back
        }
    });
}
