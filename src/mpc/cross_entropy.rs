//! The cross-entropy method, as MuJoCo MPC's `CrossEntropyPlanner` runs
//! it: candidates are drawn around a mean spline with a spread per knot
//! value; the best few (the elites) give the next mean and spread. Where
//! predictive sampling forgets every candidate but the best, the mean and
//! spread carry what the elites agree on from one iteration to the next, so
//! fewer candidates per iteration find as good a plan.
//!
//! The controls applied are those of the best candidate of the last
//! iteration, not of the mean: the mean of two good grasps can be a bad
//! one, and the best candidate has at least been rolled out.

use mujoco_rs::prelude::{MjData, MjModel};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::sampling::{control_ranges, horizon_steps, rollout};
use super::spline::Spline;
use super::workers::{parallel, StartState};
use super::{Data, MpcError, Planner, PlannerSettings, Policy, Reward};
use crate::rng::gaussian;

/// The planner. It borrows the model, and keeps one `MjData` per worker
/// so rollouts never allocate.
pub struct CrossEntropy<'m> {
    model: &'m MjModel,
    settings: PlannerSettings,
    ranges: Vec<[f64; 2]>,
    /// The sampling distribution's mean.
    mean: Spline,
    /// Its standard deviation per knot value (same layout as `mean.values`).
    spread: Vec<f64>,
    /// The best candidate of the last iteration: the plan applied.
    best: Spline,
    candidates: Vec<Spline>,
    workers: Vec<Data<'m>>,
    rng: ChaCha8Rng,
    nominal_return: f64,
    rollout_steps: u64,
}

impl<'m> CrossEntropy<'m> {
    /// A planner whose mean holds `initial` controls, with the settings'
    /// `noise` as its first spread.
    pub fn new(
        model: &'m MjModel,
        settings: PlannerSettings,
        initial: &[f64],
        seed: u64,
    ) -> Result<Self, MpcError> {
        settings.validate_start(model, initial)?;
        let ranges = control_ranges(model)?;
        let spacing = settings.horizon / (settings.knots - 1) as f64;
        let mean = Spline::constant(0.0, spacing, settings.knots, initial);
        let spread = (0..mean.values.len())
            .map(|j| {
                let [lo, hi] = ranges[j % mean.nu];
                settings.noise * (hi - lo)
            })
            .collect();
        let workers = (0..settings.workers())
            .map(|_| MjData::new(model))
            .collect();
        Ok(Self {
            model,
            candidates: vec![mean.clone(); settings.samples],
            best: mean.clone(),
            mean,
            spread,
            ranges,
            workers,
            rng: ChaCha8Rng::seed_from_u64(seed),
            settings,
            nominal_return: 0.0,
            rollout_steps: 0,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    /// Candidate 0 is the last best plan and candidate 1 the mean, both
    /// unperturbed and moved to `now`; the rest are drawn around the mean.
    fn sample_candidates(&mut self, now: f64) {
        self.mean = self.mean.shifted(now);
        self.best = self.best.shifted(now);
        let nu = self.mean.nu;
        for (i, c) in self.candidates.iter_mut().enumerate() {
            if i == 0 {
                c.clone_from(&self.best);
                continue;
            }
            c.clone_from(&self.mean);
            if i == 1 {
                continue;
            }
            for (j, v) in c.values.iter_mut().enumerate() {
                let [lo, hi] = self.ranges[j % nu];
                *v = (*v + gaussian(&mut self.rng) * self.spread[j]).clamp(lo, hi);
            }
        }
    }

    /// The mean and spread of the elites; the spread kept between
    /// `min_noise` and `noise` of each range.
    fn refit(&mut self, elites: &[usize]) {
        let nu = self.mean.nu;
        let n = elites.len() as f64;
        for j in 0..self.mean.values.len() {
            let mean = elites
                .iter()
                .map(|&e| self.candidates[e].values[j])
                .sum::<f64>()
                / n;
            let var = elites
                .iter()
                .map(|&e| (self.candidates[e].values[j] - mean).powi(2))
                .sum::<f64>()
                / n;
            let [lo, hi] = self.ranges[j % nu];
            let (floor, ceiling) = (
                self.settings.min_noise * (hi - lo),
                self.settings.noise.max(self.settings.min_noise) * (hi - lo),
            );
            self.mean.values[j] = mean;
            self.spread[j] = var.sqrt().clamp(floor, ceiling);
        }
    }
}

impl<'m> Planner<'m> for CrossEntropy<'m> {
    fn iterate(&mut self, state: &Data, reward: &Reward) -> Result<(), MpcError> {
        let dt = self.model.opt().timestep;
        let steps = horizon_steps(self.model, &self.settings);
        self.sample_candidates(state.time());
        let candidates = &self.candidates;
        let start = StartState::of(state);
        let returns = parallel(&mut self.workers, candidates.len(), |data, i| {
            rollout(data, &start, &candidates[i], reward, steps, dt)
        })?;
        self.rollout_steps += (steps * self.candidates.len()) as u64;
        let mut order: Vec<usize> = (0..returns.len()).collect();
        // Best first; ties keep index order, so the run is deterministic.
        order.sort_by(|&a, &b| returns[b].total_cmp(&returns[a]));
        let value = returns[order[0]];
        if !value.is_finite() {
            return Err(MpcError::Diverged { time: state.time() });
        }
        self.best = self.candidates[order[0]].clone();
        self.nominal_return = value;
        let elites: Vec<usize> = order
            .into_iter()
            .take(self.settings.elites)
            .filter(|&i| returns[i].is_finite())
            .collect();
        self.refit(&elites);
        Ok(())
    }

    fn action(&self, state: &Data, u: &mut [f64]) {
        self.best.eval(state.time(), u);
    }

    fn policy(&self) -> Box<dyn Policy + 'm> {
        Box::new(self.best.clone())
    }

    fn nominal_return(&self) -> f64 {
        self.nominal_return
    }

    fn rollout_steps(&self) -> u64 {
        self.rollout_steps
    }
}
