//! Chunked loops that run on rayon when the `parallel` feature is on and more than one thread is
//! asked for. Chunk boundaries depend only on the data length, never on the thread count, and
//! per-chunk results come back in chunk order, so every reduction is summed in the same order
//! whatever the number of threads: that is what makes results bitwise identical.

/// Items per chunk: large enough that scheduling costs nothing, small enough to balance 2-16
/// threads on 10^4..10^6 items.
pub const CHUNK: usize = 2048;

/// The index ranges of the chunks of `n` items, in order; one empty range when `n` is 0, so
/// that a loop over them always has a first chunk to own what lies before any item.
pub fn chunk_ranges(n: usize) -> Vec<std::ops::Range<usize>> {
    (0..n.max(1))
        .step_by(CHUNK)
        .map(|s| s..(s + CHUNK).min(n))
        .collect()
}

/// Run `f(first_index, chunk_a, chunk_b)` over matching chunks of two equal-length slices and
/// return the per-chunk results in order.
pub fn map_chunks2<A, B, R, F>(a: &mut [A], b: &mut [B], parallel: bool, f: F) -> Vec<R>
where
    A: Send,
    B: Send,
    R: Send,
    F: Fn(usize, &mut [A], &mut [B]) -> R + Sync + Send,
{
    debug_assert_eq!(a.len(), b.len());
    #[cfg(feature = "parallel")]
    if parallel && a.len() > CHUNK {
        use rayon::prelude::*;
        return a
            .par_chunks_mut(CHUNK)
            .zip(b.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(k, (ca, cb))| f(k * CHUNK, ca, cb))
            .collect();
    }
    let _ = parallel;
    a.chunks_mut(CHUNK)
        .zip(b.chunks_mut(CHUNK))
        .enumerate()
        .map(|(k, (ca, cb))| f(k * CHUNK, ca, cb))
        .collect()
}

/// Run `f` over a list of independent work items (e.g. pre-split chunks of several arrays),
/// returning results in order.
pub fn map_items<T, R, F>(items: Vec<T>, parallel: bool, f: F) -> Vec<R>
where
    T: Send,
    R: Send,
    F: Fn(T) -> R + Sync + Send,
{
    #[cfg(feature = "parallel")]
    if parallel && items.len() > 1 {
        use rayon::prelude::*;
        return items.into_par_iter().map(f).collect();
    }
    let _ = parallel;
    items.into_iter().map(f).collect()
}

/// Split a mutable slice into consecutive chunks of `CHUNK` items.
pub fn split_mut<T>(mut s: &mut [T]) -> Vec<&mut [T]> {
    let mut out = Vec::with_capacity(s.len() / CHUNK + 1);
    while s.len() > CHUNK {
        let (head, tail) = s.split_at_mut(CHUNK);
        out.push(head);
        s = tail;
    }
    out.push(s);
    out
}

/// Split a mutable slice into the consecutive `spans` (from its start; the last may end short
/// of the slice's end, the rest is left out).
pub fn split_spans<T>(
    mut s: &mut [T],
    spans: impl Iterator<Item = std::ops::Range<usize>>,
) -> Vec<&mut [T]> {
    let mut out = Vec::new();
    let mut at = 0;
    for r in spans {
        debug_assert_eq!(r.start, at);
        let (head, tail) = std::mem::take(&mut s).split_at_mut(r.len());
        out.push(head);
        s = tail;
        at = r.end;
    }
    out
}

/// `n` copies of `x`, written by the threads when `parallel` (a rebuild's zeroed contact
/// outputs are a few MB: about 0.4 ms to write on one thread at 50k discs).
pub fn filled<T: Clone + Send + Sync>(x: T, n: usize, parallel: bool) -> Vec<T> {
    #[cfg(feature = "parallel")]
    if parallel && n > CHUNK {
        use rayon::prelude::*;
        let mut v = Vec::with_capacity(n);
        v.par_extend(rayon::iter::repeat_n(x, n).with_min_len(CHUNK));
        return v;
    }
    let _ = parallel;
    vec![x; n]
}

/// Run `a` and `b` and return both results; at the same time when `parallel` (rayon's join:
/// an idle thread takes `b`, or steals from `a`'s own parallel loops), so that a short pass
/// that does not split, such as the wall contacts', does not leave the other threads idle.
pub fn join<RA, RB>(
    parallel: bool,
    a: impl FnOnce() -> RA + Send,
    b: impl FnOnce() -> RB + Send,
) -> (RA, RB)
where
    RA: Send,
    RB: Send,
{
    #[cfg(feature = "parallel")]
    if parallel {
        return rayon::join(a, b);
    }
    let _ = parallel;
    (a(), b())
}

/// A rayon pool owned by one world, rebuilt if the process forked since it was made (a forked
/// child inherits the pool's memory but not its threads: Dask and multiprocessing fork).
pub struct Pool {
    #[cfg(feature = "parallel")]
    pid: u32,
    #[cfg(feature = "parallel")]
    pool: rayon::ThreadPool,
}

#[cfg(feature = "parallel")]
impl Pool {
    /// A pool of `threads` threads, made in this process.
    pub fn new(threads: usize) -> crate::error::Result<Pool> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| crate::error::Error::invalid("threads", e.to_string()))?;
        Ok(Pool {
            pid: std::process::id(),
            pool,
        })
    }

    /// Whether this process made the pool (its threads exist here).
    pub fn made_here(&self) -> bool {
        self.pid == std::process::id()
    }

    /// Run `f` on the pool's threads.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.pool.install(f)
    }
}

/// Run `f` on the current rayon pool with its other threads kept awake: each spins, taking any
/// work the pool has, instead of going to sleep between the step's parallel passes. rayon puts
/// an idle thread to sleep after a few dozen polls (~30 us here), and waking it takes ~50 us
/// (measured with `perf sched` on this machine kind: 3 sleeps per 50k-disc step on 2 threads,
/// 7% of the threads' time). A step has several passes a few hundred microseconds apart, so
/// the threads would sleep and wake several times per step. Each spinning thread also yields to
/// the OS between polls, so that a machine with more runnable threads than cores still gets
/// its time slices shared. Which thread runs which chunk never changes a result (see above).
pub fn with_pool_awake<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    #[cfg(feature = "parallel")]
    {
        use std::sync::atomic::{AtomicBool, Ordering};
        let others = rayon::current_num_threads().saturating_sub(1);
        let Some(owner) = rayon::current_thread_index() else {
            return f();
        };
        if others == 0 {
            return f();
        }
        // Set when `f` returns or unwinds: a panic in `f` must not leave the spinners waiting
        // (the scope would then never end).
        struct Done<'a>(&'a AtomicBool);
        impl Drop for Done<'_> {
            fn drop(&mut self) {
                self.0.store(true, Ordering::Release);
            }
        }
        let done = AtomicBool::new(false);
        return rayon::scope(|s| {
            for _ in 0..others {
                s.spawn(|_| {
                    // The owner runs this only if it took the job itself while waiting inside
                    // `f`; spinning there would wait for `f`, which waits for it.
                    if rayon::current_thread_index() == Some(owner) {
                        return;
                    }
                    while !done.load(Ordering::Acquire) {
                        if rayon::yield_now() == Some(rayon::Yield::Idle) {
                            std::thread::yield_now();
                        }
                    }
                });
            }
            let _done = Done(&done);
            f()
        });
    }
    #[allow(unreachable_code)]
    f()
}

#[cfg(all(test, feature = "parallel"))]
mod tests {
    use super::*;

    fn pool(n: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    }

    #[test]
    fn awake_pool_runs_the_passes_and_returns() {
        // More threads than this machine's cores too: the spinners yield to the OS.
        for n in [1, 2, 5] {
            let sums = pool(n).install(|| {
                with_pool_awake(|| {
                    (0..50)
                        .map(|k| map_items((0..64u64).collect(), true, |i| i * k))
                        .map(|v| v.iter().sum::<u64>())
                        .sum::<u64>()
                })
            });
            // sum over k < 50 of k * (0 + ... + 63) = 1225 * 2016.
            assert_eq!(sums, 1225 * 2016, "{n} threads");
        }
        // Outside a pool it just runs the closure.
        assert_eq!(with_pool_awake(|| 7), 7);
    }

    #[test]
    fn a_panic_inside_does_not_leave_the_pool_spinning() {
        // Without the drop guard the spinners never see the end and the scope never returns.
        let p = pool(2);
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            p.install(|| with_pool_awake(|| -> u32 { panic!("engine bug") }))
        }));
        assert!(r.is_err());
        // The pool is usable afterwards.
        assert_eq!(p.install(|| with_pool_awake(|| 3)), 3);
    }
}
