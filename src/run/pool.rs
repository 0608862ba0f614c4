//! The thread pool every analysis of a binary runs on, sized so that the process
//! stays within its address-space limit.
//!
//! Rows (cases × sweep values) are the unit of parallelism: each row runs on one
//! worker from start to end, and faer's own parallelism is switched off
//! ([`faer::Par::Seq`]), so no row waits for another thread while it runs (no nested
//! waiting, a bounded stack) and every result is independent of the thread count.
//!
//! faer's x86 matrix-product kernels reserve a thread-local buffer of about twice the
//! L3 cache size in every thread that runs a large dense product (virtual memory,
//! never touched: 960 MiB per thread on a machine reporting a 480 MiB L3). Under
//! `ulimit -v` the pool therefore has at most
//! `(limit − RESERVE) / (2·L3 + THREAD_OVERHEAD)` workers (at least one), and the
//! binaries run everything inside [`Pool::install`] so that the main thread never
//! runs a faer kernel.

use crate::host::{l3_cache_bytes, soft_limit, Limit};

/// Address space kept free for the data of the rows in flight, the binary and the
/// main thread [bytes].
pub const RESERVE: u64 = 1 << 30;

/// Address space of a worker besides the matrix-product buffer: its stack and its
/// allocator arena [bytes].
pub const THREAD_OVERHEAD: u64 = 72 << 20;

/// The analysis thread pool.
pub struct Pool {
    pool: rayon::ThreadPool,
    /// Number of workers.
    pub threads: usize,
    /// Set when the address-space limit lowered the requested thread count: what to
    /// tell the user.
    pub capped: Option<String>,
}

/// Errors building the pool.
#[derive(Debug, thiserror::Error)]
#[error("cannot start the analysis threads: {0}")]
pub struct PoolError(String);

/// The largest number of workers an address-space limit of `limit` bytes allows,
/// with a per-thread buffer of `2·l3` bytes.
pub fn thread_budget(limit: Option<u64>, l3: Option<u64>) -> Option<usize> {
    let limit = limit?;
    let per_thread = 2 * l3.unwrap_or(0) + THREAD_OVERHEAD;
    Some((limit.saturating_sub(RESERVE) / per_thread).max(1) as usize)
}

/// The requested thread count: `requested`, else `RAYON_NUM_THREADS`, else the
/// number of logical CPUs.
fn requested_threads(requested: Option<usize>) -> usize {
    requested
        .filter(|&n| n > 0)
        .or_else(|| {
            std::env::var("RAYON_NUM_THREADS")
                .ok()
                .and_then(|s| s.trim().parse().ok())
                .filter(|&n: &usize| n > 0)
        })
        .or_else(|| std::thread::available_parallelism().ok().map(|n| n.get()))
        .unwrap_or(1)
}

impl Pool {
    /// The pool for `requested` workers (`None`: `RAYON_NUM_THREADS`, else the logical
    /// CPUs), lowered to the address-space budget. Also switches faer's global
    /// parallelism off (see the module docs).
    pub fn new(requested: Option<usize>) -> Result<Pool, PoolError> {
        faer::set_global_parallelism(faer::Par::Seq);
        let want = requested_threads(requested);
        let limit = soft_limit(Limit::AddressSpace);
        let budget = thread_budget(limit, l3_cache_bytes());
        let threads = budget.map_or(want, |b| want.min(b));
        let capped = (threads < want).then(|| {
            format!(
                "{threads} analysis thread(s) instead of {want}: the address-space limit (ulimit -v) of {} MB leaves room for {threads} (each thread reserves about twice the {} MB L3 cache for matrix products)",
                limit.unwrap_or(0) >> 20,
                l3_cache_bytes().unwrap_or(0) >> 20
            )
        });
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|k| format!("rotorfrm-{k}"))
            .build()
            .map_err(|e| PoolError(e.to_string()))?;
        Ok(Pool {
            pool,
            threads,
            capped,
        })
    }

    /// Runs `f` on the pool (the calling thread waits).
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.pool.install(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_leaves_room_for_the_buffers() {
        let mib = 1u64 << 20;
        // the machine of issue 13: 480 MiB L3, ulimit -v 4000000 (kB)
        let b = thread_budget(Some(4_000_000 * 1024), Some(480 * mib)).unwrap();
        assert_eq!(b, 2);
        assert_eq!(thread_budget(None, Some(480 * mib)), None, "unlimited");
        assert_eq!(
            thread_budget(Some(mib), Some(480 * mib)),
            Some(1),
            "at least one"
        );
        assert_eq!(thread_budget(Some(64 << 30), Some(32 * mib)), Some(474));
    }
}
