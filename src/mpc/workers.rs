//! Rollouts spread over the planner's workers, one `MjData` each.

use std::sync::atomic::{AtomicUsize, Ordering};

use super::{Data, MpcError};

/// Run `job(worker, index)` for every index in `0..n`, spread over the
/// workers; the results in index order, or an error if a worker panicked.
/// Workers take indices one at a time from a shared counter, so a rollout
/// slowed by contacts does not leave the other workers idle.
pub(super) fn parallel<'m, T: Send>(
    workers: &mut [Data<'m>],
    n: usize,
    job: impl Fn(&mut Data<'m>, usize) -> T + Sync,
) -> Result<Vec<T>, MpcError> {
    let next = AtomicUsize::new(0);
    let mut parts: Vec<(usize, T)> = std::thread::scope(|scope| {
        let handles: Vec<_> = workers
            .iter_mut()
            .map(|data| {
                let (next, job) = (&next, &job);
                scope.spawn(move || {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= n {
                            break;
                        }
                        out.push((i, job(data, i)));
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_default())
            .collect()
    });
    if parts.len() != n {
        return Err(MpcError::WorkerStopped);
    }
    parts.sort_by_key(|p| p.0);
    Ok(parts.into_iter().map(|p| p.1).collect())
}
