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

use mujoco_rs::prelude::MjModel;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::sampling::{constant_plan, control_ranges, Rollouts};
use super::spline::Spline;
use super::{Data, MpcError, Planner, PlannerSettings, Policy, Reward};
use crate::rng::gaussian;

/// The planner. It borrows the model, and keeps one `MjData` per worker
/// so rollouts never allocate.
pub struct CrossEntropy<'m> {
    settings: PlannerSettings,
    ranges: Vec<[f64; 2]>,
    /// The sampling distribution's mean.
    mean: Spline,
    /// Its standard deviation per knot value (same layout as `mean.values`).
    spread: Vec<f64>,
    /// The best candidate of the last iteration: the plan applied.
    best: Spline,
    rollouts: Rollouts<'m>,
    rng: ChaCha8Rng,
    nominal_return: f64,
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
        let mean = constant_plan(&settings, initial);
        let spread = (0..mean.values.len())
            .map(|j| {
                let [lo, hi] = ranges[j % mean.nu];
                settings.noise * (hi - lo)
            })
            .collect();
        Ok(Self {
            rollouts: Rollouts::new(model, &settings, &mean),
            best: mean.clone(),
            mean,
            spread,
            ranges,
            rng: ChaCha8Rng::seed_from_u64(seed),
            settings,
            nominal_return: 0.0,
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
        for (i, c) in self.rollouts.candidates.iter_mut().enumerate() {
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
        let candidates = &self.rollouts.candidates;
        for j in 0..self.mean.values.len() {
            let mean = elites.iter().map(|&e| candidates[e].values[j]).sum::<f64>() / n;
            let var = elites
                .iter()
                .map(|&e| (candidates[e].values[j] - mean).powi(2))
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
        self.sample_candidates(state.time());
        let returns = self.rollouts.run(state, reward)?;
        let mut order: Vec<usize> = (0..returns.len()).collect();
        // Best first; ties keep index order, so the run is deterministic.
        order.sort_by(|&a, &b| returns[b].total_cmp(&returns[a]));
        let value = returns[order[0]];
        if !value.is_finite() {
            return Err(MpcError::Diverged { time: state.time() });
        }
        self.best = self.rollouts.candidates[order[0]].clone();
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
        self.rollouts.steps_taken
    }
}
