//! Predictive sampling (Howell et al., "Predictive Sampling: Real-time
//! Behaviour Synthesis with MuJoCo"): re-sample the nominal spline onto
//! knots starting now, roll out the nominal and `N − 1` noisy copies in
//! parallel, keep the best.

use mujoco_rs::prelude::{MjData, MjModel, MjtObjBase};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::spline::Spline;
use super::workers::{parallel, StartState};
use super::{Data, MpcError, Planner, PlannerSettings, Policy, Reward, SettingsError};
use crate::rng::gaussian;

/// The planner. It borrows the model, and keeps one `MjData` per worker
/// so rollouts never allocate.
pub struct PredictiveSampling<'m> {
    settings: PlannerSettings,
    ranges: Vec<[f64; 2]>,
    nominal: Spline,
    rollouts: Rollouts<'m>,
    rng: ChaCha8Rng,
    nominal_return: f64,
}

impl<'m> PredictiveSampling<'m> {
    /// A planner whose nominal holds `initial` controls.
    pub fn new(
        model: &'m MjModel,
        settings: PlannerSettings,
        initial: &[f64],
        seed: u64,
    ) -> Result<Self, MpcError> {
        settings.validate_start(model, initial)?;
        let nominal = constant_plan(&settings, initial);
        Ok(Self {
            ranges: control_ranges(model)?,
            rollouts: Rollouts::new(model, &settings, &nominal),
            nominal,
            rng: ChaCha8Rng::seed_from_u64(seed),
            settings,
            nominal_return: 0.0,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    fn sample_candidates(&mut self, now: f64) {
        self.nominal = self.nominal.shifted(now);
        let nu = self.nominal.nu;
        for (i, c) in self.rollouts.candidates.iter_mut().enumerate() {
            c.clone_from(&self.nominal);
            if i == 0 {
                continue;
            }
            for (j, v) in c.values.iter_mut().enumerate() {
                let [lo, hi] = self.ranges[j % nu];
                *v = (*v + gaussian(&mut self.rng) * self.settings.noise * (hi - lo)).clamp(lo, hi);
            }
        }
    }
}

/// The spline holding `initial` at every one of the settings' knots.
pub(super) fn constant_plan(settings: &PlannerSettings, initial: &[f64]) -> Spline {
    let spacing = settings.horizon / (settings.knots - 1) as f64;
    Spline::constant(0.0, spacing, settings.knots, initial)
}

/// Candidate splines and the workers that roll them out, one `MjData`
/// each: what predictive sampling and the cross-entropy method share.
pub(super) struct Rollouts<'m> {
    model: &'m MjModel,
    /// The candidates of the next (or last) iteration.
    pub candidates: Vec<Spline>,
    workers: Vec<Data<'m>>,
    steps: usize,
    /// Physics steps taken so far.
    pub steps_taken: u64,
}

impl<'m> Rollouts<'m> {
    /// `settings.samples` copies of `plan`, and the settings' workers.
    pub fn new(model: &'m MjModel, settings: &PlannerSettings, plan: &Spline) -> Self {
        Rollouts {
            model,
            candidates: vec![plan.clone(); settings.samples],
            workers: (0..settings.workers())
                .map(|_| MjData::new(model))
                .collect(),
            steps: (settings.horizon / model.opt().timestep).round().max(1.0) as usize,
            steps_taken: 0,
        }
    }

    /// Every candidate rolled out from `state` over the horizon; their
    /// returns in candidate order.
    pub fn run(&mut self, state: &Data, reward: &Reward) -> Result<Vec<f64>, MpcError> {
        let (dt, steps) = (self.model.opt().timestep, self.steps);
        let start = StartState::of(state);
        let candidates = &self.candidates;
        let returns = parallel(&mut self.workers, candidates.len(), |data, i| {
            rollout(data, &start, &candidates[i], reward, steps, dt)
        })?;
        self.steps_taken += (steps * candidates.len()) as u64;
        Ok(returns)
    }
}

/// Every actuator's control range. Noise is a fraction of each range and
/// every sample is clamped into it, so an actuator without one would never
/// move: that is an error naming it.
pub(super) fn control_ranges(model: &MjModel) -> Result<Vec<[f64; 2]>, MpcError> {
    let ranges = model.actuator_ctrlrange().to_vec();
    if let Some(j) = ranges
        .iter()
        .position(|&[lo, hi]| hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater))
    {
        let name = model
            .id_to_name(MjtObjBase::mjOBJ_ACTUATOR, j)
            .map_or_else(|| format!("#{j}"), |n| format!("`{n}`"));
        return Err(SettingsError::NoControlRange { actuator: name }.into());
    }
    Ok(ranges)
}

/// Roll `plan` out from `state` in `data` for `steps` steps; the summed
/// reward times the time step, or −∞ when the state blows up.
fn rollout(
    data: &mut Data,
    state: &StartState,
    plan: &Spline,
    reward: &Reward,
    steps: usize,
    dt: f64,
) -> f64 {
    if !state.load(data) {
        return f64::NEG_INFINITY;
    }
    let mut total = 0.0;
    let mut u = vec![0.0; plan.nu];
    for _ in 0..steps {
        plan.eval(data.time(), &mut u);
        data.ctrl_mut().copy_from_slice(&u);
        data.step();
        total += reward.eval(data) * dt;
    }
    if total.is_finite() && data.qpos().iter().all(|q| q.is_finite()) {
        total
    } else {
        f64::NEG_INFINITY
    }
}

impl<'m> Planner<'m> for PredictiveSampling<'m> {
    fn iterate(&mut self, state: &Data, reward: &Reward) -> Result<(), MpcError> {
        self.sample_candidates(state.time());
        let returns = self.rollouts.run(state, reward)?;
        let (best, &value) = returns
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("at least one sample");
        if !value.is_finite() {
            return Err(MpcError::Diverged { time: state.time() });
        }
        self.nominal = self.rollouts.candidates[best].clone();
        self.nominal_return = value;
        Ok(())
    }

    fn action(&self, state: &Data, u: &mut [f64]) {
        self.nominal.eval(state.time(), u);
    }

    fn policy(&self) -> Box<dyn Policy + 'm> {
        Box::new(self.nominal.clone())
    }

    fn nominal_return(&self) -> f64 {
        self.nominal_return
    }

    fn rollout_steps(&self) -> u64 {
        self.rollouts.steps_taken
    }
}
