//! Rollouts spread over the planner's workers, one `MjData` each.

use std::sync::atomic::{AtomicUsize, Ordering};

use super::{Data, MpcError};
use crate::envs::mujoco::STATE_INTEGRATION as STATE;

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

/// The state a planning iteration starts from, read once from the
/// simulation and written into a worker's data before each rollout.
///
/// Through `mj_getState`/`mj_setState` rather than `mj_copyState`: the
/// latter needs the two models' layouts identical, and a planning model
/// may differ from the simulated one in its geoms' contact dimensions,
/// which are part of the layout. The integration state itself has the
/// same size in both.
pub(super) struct StartState {
    values: Vec<f64>,
    time: f64,
}

impl StartState {
    /// The integration state of `data`.
    pub fn of(data: &Data) -> StartState {
        let mut values = vec![0.0; data.model().state_size(STATE)];
        data.read_state_into(STATE, &mut values);
        StartState {
            values,
            time: data.time(),
        }
    }

    /// Its simulated time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Put this state into `data`; false if `data`'s model has another
    /// state size.
    pub fn load(&self, data: &mut Data) -> bool {
        data.set_state(&self.values, STATE).is_ok()
    }
}
