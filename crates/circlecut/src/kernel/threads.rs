//! Threads: one level's edges split into chunks that rayon runs side by side, for levels large
//! enough to pay for it. Each chunk runs the same code a single thread would, so the result is the
//! same bit for bit, whatever the number of threads.
//!
//! A call never asks for more threads than the machine has cores: a request above that is clamped,
//! so at most one pool per count up to the core count ever exists. A pool that cannot be started
//! (no threads to be had) is not remembered: that call runs on its own thread, and a later call
//! tries again.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use rayon::prelude::*;

use super::store::fence;
use crate::Point;

/// Levels with fewer output points than this run on one thread: below it, handing work to other
/// threads costs more than it saves (measured with `make bench`).
pub const PARALLEL_MIN_POINTS: usize = 1 << 16;

/// How many threads a call may use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Threads {
    /// Every core, for levels of at least [`PARALLEL_MIN_POINTS`] points.
    #[default]
    Auto,
    /// At most this many, and at most one per core (0 and 1: never leave the calling thread).
    Fixed(usize),
}

impl Threads {
    /// The number of threads this asks for on this machine: clamped to its cores.
    pub fn count(self) -> usize {
        let cores = cores();
        match self {
            Threads::Auto => cores,
            Threads::Fixed(n) => n.clamp(1, cores),
        }
    }

    /// Runs `work` where the kernels' parallel loops use this many threads; `work` learns whether
    /// it may split its loops.
    pub(crate) fn install<T: Send>(self, work: impl FnOnce(bool) -> T + Send) -> T {
        match self.count() {
            1 => work(false),
            n => match pool(n) {
                Some(pool) => pool.install(|| work(true)),
                // No threads to be had: the same work on the calling thread.
                None => work(false),
            },
        }
    }
}

fn cores() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// The pool of `threads` threads (at most the core count), started on first use in this process.
/// A process forked from one that had pools inherits them without their threads (fork copies only
/// the calling thread), and a call into such a pool would wait forever: the child starts its own,
/// and leaves the parent's alone (dropping them would signal threads that are not there).
fn pool(threads: usize) -> Option<Arc<rayon::ThreadPool>> {
    type Pools = (u32, HashMap<usize, Arc<rayon::ThreadPool>>);
    static POOLS: OnceLock<Mutex<Pools>> = OnceLock::new();
    let mut pools = POOLS.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    let process = std::process::id();
    if pools.0 != process {
        std::mem::forget(std::mem::take(&mut pools.1));
        pools.0 = process;
    }
    if let Some(pool) = pools.1.get(&threads) {
        return Some(Arc::clone(pool));
    }
    let pool = Arc::new(rayon::ThreadPoolBuilder::new().num_threads(threads).build().ok()?);
    pools.1.insert(threads, Arc::clone(&pool));
    Some(pool)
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
