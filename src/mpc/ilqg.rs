//! iLQG (Tassa, Erez and Todorov 2012, as MuJoCo MPC runs it): linearise
//! the dynamics and the cost around the nominal trajectory by finite
//! differences, solve the local LQR problem backwards in time, and search
//! along the resulting step; what comes out is a time-varying feedback
//! policy `u = ū + K (x − x̄)`, applied at every physics step.
//!
//! L2R planned locomotion with iLQG. Here it is an alternative for
//! experiments (`method = "ilqg"`), not the default: on the quadruped it
//! sits down and lifts a paw, but through the feet's contacts its local
//! model holds only for short steps, and on stand-on-hind-legs it fails
//! where predictive sampling with a longer horizon succeeds (BENCHMARKS.md,
//! "MPC tasks").
//!
//! Controls are held over planning steps of [`PlannerSettings::ilqg_step`]
//! seconds (MuJoCo MPC's `agent_timestep`), so the derivatives are taken
//! per planning step rather than per physics step.

use mujoco_rs::prelude::{MjData, MjModel};
use nalgebra::{DMatrix, DVector};

use super::workers::{parallel, StartState};
use super::{Data, MpcError, Planner, PlannerSettings, Policy, Reward};

/// Finite-difference step on states and controls.
const EPS: f64 = 1e-6;

/// Line-search step sizes, largest first (MuJoCo MPC searches 1 … 1e-3).
const STEPS: [f64; 8] = [1.0, 0.5, 0.25, 0.1, 0.03, 0.01, 0.003, 0.001];

/// Bounds of the adaptive regularisation.
const MU_MIN: f64 = 1e-6;
const MU_MAX: f64 = 1e3;

/// A point of a trajectory: the parts of the state a plan changes.
#[derive(Clone, Debug, Default)]
struct Point {
    time: f64,
    qpos: Vec<f64>,
    qvel: Vec<f64>,
    act: Vec<f64>,
    /// The constraint solver's starting guess: without it, finite
    /// differences through contacts pick up the solver's tolerance.
    warmstart: Vec<f64>,
}

impl Point {
    fn of(data: &Data) -> Point {
        Point {
            time: data.time(),
            qpos: data.qpos().to_vec(),
            qvel: data.qvel().to_vec(),
            act: data.act().to_vec(),
            warmstart: data.qacc_warmstart().to_vec(),
        }
    }

    fn load(&self, data: &mut Data) {
        data.set_time(self.time);
        data.qpos_mut().copy_from_slice(&self.qpos);
        data.qvel_mut().copy_from_slice(&self.qvel);
        data.act_mut().copy_from_slice(&self.act);
        data.qacc_warmstart_mut().copy_from_slice(&self.warmstart);
    }
}

/// The state difference `b − a` in the tangent space (`2 nv + na`): the
/// quaternion of a free joint differs by a rotation vector, not by its
/// four numbers.
fn difference(model: &MjModel, a: &Point, b: &Point, out: &mut [f64]) {
    let nv = a.qvel.len();
    model.differentiate_pos_into(1.0, &a.qpos, &b.qpos, &mut out[..nv]);
    for (o, (x, y)) in out[nv..2 * nv].iter_mut().zip(a.qvel.iter().zip(&b.qvel)) {
        *o = y - x;
    }
    for (o, (x, y)) in out[2 * nv..].iter_mut().zip(a.act.iter().zip(&b.act)) {
        *o = y - x;
    }
}

/// `p` moved by `scale · e_j` in the tangent space.
fn perturbed(model: &MjModel, p: &Point, j: usize, scale: f64) -> Point {
    let nv = p.qvel.len();
    let mut q = p.clone();
    if j < nv {
        let mut dv = vec![0.0; nv];
        dv[j] = 1.0;
        model.integrate_pos(&mut q.qpos, &dv, scale);
    } else if j < 2 * nv {
        q.qvel[j - nv] += scale;
    } else {
        q.act[j - 2 * nv] += scale;
    }
    q
}

/// The linearisation at one planning step.
struct Derivatives {
    /// Next state by state and by control: `nx × nx`, `nx × nu`.
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    /// Cost gradient (`nx + nu`) and its Gauss–Newton Hessian.
    grad: DVector<f64>,
    hess: DMatrix<f64>,
}

/// The planner's feedback policy around its nominal trajectory.
#[derive(Clone, Debug, Default)]
struct FeedbackPlan {
    /// Start of the first planning step.
    start: f64,
    /// `T` controls held over one planning step each.
    controls: Vec<Vec<f64>>,
    /// `T + 1` states at the planning-step boundaries.
    states: Vec<Point>,
    /// Per planning step `nu × nx` feedback gains.
    gains: Vec<DMatrix<f64>>,
    /// Per planning step, the nominal's tangent-space motion over it (for
    /// the reference state inside a step).
    drift: Vec<Vec<f64>>,
}

/// The iLQG planner. One `MjData` per worker; the derivatives of the
/// planning steps and the line-search rollouts are spread over them.
pub struct Ilqg<'m> {
    model: &'m MjModel,
    settings: PlannerSettings,
    ranges: Vec<[f64; 2]>,
    /// Physics steps per planning step.
    sub: usize,
    /// Planning steps over the horizon.
    steps: usize,
    policy: FeedbackPlan,
    workers: Vec<Data<'m>>,
    /// Levenberg–Marquardt regularisation of the control Hessian.
    mu: f64,
    nominal_return: f64,
    rollout_steps: u64,
}

impl<'m> Ilqg<'m> {
    /// A planner whose nominal holds `initial` controls.
    pub fn new(
        model: &'m MjModel,
        settings: PlannerSettings,
        initial: &[f64],
    ) -> Result<Self, MpcError> {
        settings.validate_start(model, initial)?;
        let dt = model.opt().timestep;
        let sub = (settings.ilqg_step / dt).round().max(1.0) as usize;
        let steps = (settings.horizon / (sub as f64 * dt)).round().max(1.0) as usize;
        let workers = (0..settings.workers())
            .map(|_| MjData::new(model))
            .collect();
        Ok(Self {
            model,
            ranges: model.actuator_ctrlrange().to_vec(),
            sub,
            steps,
            policy: FeedbackPlan {
                controls: vec![initial.to_vec(); steps],
                ..FeedbackPlan::default()
            },
            workers,
            mu: 1e-2,
            nominal_return: 0.0,
            rollout_steps: 0,
            settings,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    fn nx(&self) -> usize {
        let m = self.model.ffi();
        2 * m.nv as usize + m.na as usize
    }

    /// The old nominal's controls re-timed to start at `now`, held after
    /// its end.
    fn shifted_controls(&self, now: f64) -> Vec<Vec<f64>> {
        let h = self.sub as f64 * self.model.opt().timestep;
        let p = &self.policy;
        (0..self.steps)
            .map(|i| {
                let t = now + i as f64 * h;
                let k = (((t - p.start) / h + 1e-9).floor().max(0.0) as usize)
                    .min(p.controls.len() - 1);
                p.controls[k].clone()
            })
            .collect()
    }
}

/// What one rollout produced.
struct Rollout {
    controls: Vec<Vec<f64>>,
    states: Vec<Point>,
    total: f64,
}

/// The drift of each planning step: the tangent-space motion from its
/// first state to the next.
fn drifts(model: &MjModel, states: &[Point]) -> Vec<Vec<f64>> {
    states
        .windows(2)
        .map(|w| {
            let mut v = vec![0.0; w[0].qvel.len() * 2 + w[0].act.len()];
            difference(model, &w[0], &w[1], &mut v);
            v
        })
        .collect()
}

/// A feedback law around a nominal: `u = ū + α k + K (x − x̄(t))`.
#[derive(Clone, Copy)]
struct Feedback<'a> {
    /// Feedforward steps `k` (none in execution: they are in `ū` by then).
    steps: Option<&'a [DVector<f64>]>,
    gains: &'a [DMatrix<f64>],
    states: &'a [Point],
    drift: &'a [Vec<f64>],
    alpha: f64,
}

impl Feedback<'_> {
    /// The correction at planning step `i`, a fraction `frac` into it.
    fn correct(&self, model: &MjModel, i: usize, frac: f64, x: &Point, u: &mut [f64]) {
        let mut dx = vec![0.0; self.drift[i].len()];
        difference(model, &self.states[i], x, &mut dx);
        for (d, m) in dx.iter_mut().zip(&self.drift[i]) {
            *d -= frac * m;
        }
        let du = &self.gains[i] * DVector::from_column_slice(&dx);
        for (j, v) in u.iter_mut().enumerate() {
            *v += du[j] + self.steps.map_or(0.0, |k| self.alpha * k[i][j]);
        }
    }
}

/// Roll out from `state`, each control held for `sub` physics steps;
/// with `feedback`, corrected at every physics step as execution will be.
fn rollout(
    planner: &Ilqg,
    data: &mut Data,
    state: &StartState,
    controls: &[Vec<f64>],
    feedback: Option<Feedback>,
    reward: &Reward,
) -> Rollout {
    let dt = planner.model.opt().timestep;
    let mut out = Rollout {
        controls: Vec::with_capacity(controls.len()),
        states: Vec::with_capacity(controls.len() + 1),
        total: 0.0,
    };
    if !state.load(data) {
        out.total = f64::NEG_INFINITY;
        return out;
    }
    let mut u = controls[0].clone();
    for (i, u0) in controls.iter().enumerate() {
        out.states.push(Point::of(data));
        for s in 0..planner.sub {
            u.copy_from_slice(u0);
            if let Some(f) = feedback {
                let x = if s == 0 {
                    out.states[i].clone()
                } else {
                    Point::of(data)
                };
                f.correct(planner.model, i, s as f64 / planner.sub as f64, &x, &mut u);
                clamp_to(&planner.ranges, &mut u);
            }
            if s == 0 {
                out.controls.push(u.clone());
            }
            data.ctrl_mut().copy_from_slice(&u);
            data.step();
            out.total += reward.eval(data) * dt;
        }
    }
    out.states.push(Point::of(data));
    if !(out.total.is_finite() && data.qpos().iter().all(|q| q.is_finite())) {
        out.total = f64::NEG_INFINITY;
    }
    out
}

/// Each term's cost `wᵢ nᵢ` (≥ 0) at `p` under controls `u`.
fn term_costs(data: &mut Data, p: &Point, u: &[f64], reward: &Reward, out: &mut Vec<f64>) {
    p.load(data);
    data.ctrl_mut().copy_from_slice(u);
    data.forward();
    reward.eval_terms(data, out);
    for v in out.iter_mut() {
        *v = -*v;
    }
}

/// Finite-difference derivatives at planning step `i` (the last index,
/// `T`, has the terminal cost only: no dynamics, no control).
fn derivatives(
    planner: &Ilqg,
    data: &mut Data,
    state: &StartState,
    i: usize,
    reward: &Reward,
) -> Derivatives {
    let (nx, model) = (planner.nx(), planner.model);
    let p = &planner.policy;
    let terminal = i == p.controls.len();
    let nu = if terminal { 0 } else { p.controls[0].len() };
    let u = &p.controls[i.min(p.controls.len() - 1)];
    let h = planner.sub as f64 * model.opt().timestep;
    state.load(data);
    let x = &p.states[i];
    let next = |data: &mut Data, x: &Point, u: &[f64]| {
        x.load(data);
        data.ctrl_mut().copy_from_slice(u);
        for _ in 0..planner.sub {
            data.step();
        }
        Point::of(data)
    };
    let base_next = (!terminal).then(|| next(data, x, u));
    let mut c0 = Vec::new();
    term_costs(data, x, u, reward, &mut c0);
    let n = nx + nu;
    let mut jac = DMatrix::zeros(c0.len(), n);
    let mut a = DMatrix::zeros(nx, nx);
    let mut b = DMatrix::zeros(nx, nu);
    let (mut c, mut dx) = (Vec::new(), vec![0.0; nx]);
    for j in 0..n {
        let (xj, uj) = if j < nx {
            (perturbed(model, x, j, EPS), u.clone())
        } else {
            let mut uj = u.clone();
            uj[j - nx] += EPS;
            (x.clone(), uj)
        };
        term_costs(data, &xj, &uj, reward, &mut c);
        for (t, (cj, c0)) in c.iter().zip(&c0).enumerate() {
            jac[(t, j)] = (cj - c0) / EPS;
        }
        if let Some(base) = &base_next {
            difference(model, base, &next(data, &xj, &uj), &mut dx);
            let col = dx.iter().map(|d| d / EPS);
            if j < nx {
                a.column_mut(j)
                    .iter_mut()
                    .zip(col)
                    .for_each(|(o, v)| *o = v);
            } else {
                b.column_mut(j - nx)
                    .iter_mut()
                    .zip(col)
                    .for_each(|(o, v)| *o = v);
            }
        }
    }
    // Each term is a weighted squared norm c = w‖r‖²; its Gauss–Newton
    // Hessian is ∇c ∇cᵀ / 2c (exact for a scalar residual, a positive
    // under-estimate for a vector one). The step's cost is c · h.
    let mut grad = DVector::zeros(n);
    let mut hess = DMatrix::zeros(n, n);
    for (t, &ct) in c0.iter().enumerate() {
        let g = jac.row(t).transpose();
        grad += &g * h;
        hess += (&g * g.transpose()) * (h / (2.0 * ct + 1e-10));
    }
    Derivatives { a, b, grad, hess }
}

/// Per planning step, the feedforward step `k` and the feedback gains `K`.
type Steps = (Vec<DVector<f64>>, Vec<DMatrix<f64>>);

/// The backward pass: feedforward steps and gains, or `None` when a
/// control Hessian is not positive definite at this regularisation.
fn backward(
    d: &[Derivatives],
    nx: usize,
    nu: usize,
    mu: f64,
    controls: &[Vec<f64>],
    ranges: &[[f64; 2]],
) -> Option<Steps> {
    let t = controls.len();
    let last = &d[t];
    let mut vx: DVector<f64> = last.grad.rows(0, nx).into_owned();
    let mut vxx: DMatrix<f64> = last.hess.view((0, 0), (nx, nx)).into_owned();
    let (mut ks, mut gains) = (vec![DVector::zeros(nu); t], vec![DMatrix::zeros(nu, nx); t]);
    for i in (0..t).rev() {
        let di = &d[i];
        let lx = di.grad.rows(0, nx);
        let lu = di.grad.rows(nx, nu);
        let lxx = di.hess.view((0, 0), (nx, nx));
        let luu = di.hess.view((nx, nx), (nu, nu));
        let lux = di.hess.view((nx, 0), (nu, nx));
        let at = di.a.transpose();
        let bt = di.b.transpose();
        let qx = lx + &at * &vx;
        let qu = lu + &bt * &vx;
        let qxx = lxx + &at * &vxx * &di.a;
        let mut quu = luu + &bt * &vxx * &di.b;
        let qux = lux + &bt * &vxx * &di.a;
        for j in 0..nu {
            quu[(j, j)] += mu;
        }
        let chol = quu.clone().cholesky()?;
        let mut k = -chol.solve(&qu);
        let mut gain = -chol.solve(&qux);
        // Box limits, simply: a step that would leave the range is cut
        // to it and that control gets no feedback.
        for j in 0..nu {
            let [lo, hi] = ranges[j];
            if hi > lo {
                let u = controls[i][j];
                let cut = (u + k[j]).clamp(lo, hi) - u;
                if cut != k[j] {
                    k[j] = cut;
                    gain.row_mut(j).fill(0.0);
                }
            }
        }
        vx = &qx + gain.transpose() * (&quu * &k) + gain.transpose() * &qu + qux.transpose() * &k;
        vxx = &qxx
            + gain.transpose() * &quu * &gain
            + gain.transpose() * &qux
            + qux.transpose() * &gain;
        vxx = (&vxx + vxx.transpose()) * 0.5;
        ks[i] = k;
        gains[i] = gain;
    }
    Some((ks, gains))
}

impl<'m> Planner<'m> for Ilqg<'m> {
    fn iterate(&mut self, now: &Data, reward: &Reward) -> Result<(), MpcError> {
        let state = &StartState::of(now);
        let controls = self.shifted_controls(state.time());
        let mut workers = std::mem::take(&mut self.workers);
        let nominal = rollout(self, &mut workers[0], state, &controls, None, reward);
        self.rollout_steps += (self.sub * self.steps) as u64;
        if !nominal.total.is_finite() {
            self.workers = workers;
            return Err(MpcError::Diverged { time: state.time() });
        }
        self.policy.start = state.time();
        self.policy.controls = nominal.controls;
        self.policy.states = nominal.states;
        let this = &*self;
        let d = parallel(&mut workers, this.steps + 1, |data, i| {
            derivatives(this, data, state, i, reward)
        });
        let d = match d {
            Ok(d) => d,
            Err(e) => {
                self.workers = workers;
                return Err(e);
            }
        };
        self.rollout_steps += ((self.nx() + self.ranges.len()) * self.sub * self.steps) as u64;
        let (nx, nu) = (self.nx(), self.ranges.len());
        let mut solved = None;
        for _ in 0..12 {
            solved = backward(&d, nx, nu, self.mu, &self.policy.controls, &self.ranges);
            if solved.is_some() {
                break;
            }
            self.mu = (self.mu * 10.0).max(MU_MIN);
        }
        let Some((ks, gains)) = solved else {
            self.workers = workers;
            return Err(MpcError::NoDescent);
        };
        let this = &*self;
        let drift = drifts(self.model, &self.policy.states);
        let tries = parallel(&mut workers, STEPS.len(), |data, s| {
            let fb = Feedback {
                steps: Some(&ks),
                gains: &gains,
                states: &this.policy.states,
                drift: &drift,
                alpha: STEPS[s],
            };
            rollout(this, data, state, &this.policy.controls, Some(fb), reward)
        });
        self.workers = workers;
        let tries = tries?;
        self.rollout_steps += (self.sub * self.steps * STEPS.len()) as u64;
        let (step, best) = tries
            .into_iter()
            .enumerate()
            .max_by(|a, b| a.1.total.total_cmp(&b.1.total))
            .expect("at least one step size");
        // Contacts make the local model poor far from the nominal: when
        // only a short step helps, damp the next steps (and the gains) by
        // regularising more; when the full step works, regularise less.
        let improved = best.total > nominal.total;
        if improved {
            self.policy.controls = best.controls;
            self.policy.states = best.states;
            self.nominal_return = best.total;
        } else {
            self.nominal_return = nominal.total;
        }
        self.mu = if improved && step == 0 {
            (self.mu * 0.5).max(MU_MIN)
        } else if improved && step <= 2 {
            self.mu
        } else {
            (self.mu * 4.0).clamp(MU_MIN, MU_MAX)
        };
        self.policy.drift = drifts(self.model, &self.policy.states);
        // Gains that made every step worse are not trusted in execution.
        self.policy.gains = if improved {
            gains
        } else {
            vec![DMatrix::zeros(nu, nx); self.steps]
        };
        Ok(())
    }

    fn action(&self, state: &Data, u: &mut [f64]) {
        apply_feedback(self.model, &self.ranges, self.sub, &self.policy, state, u);
    }

    fn policy(&self) -> Box<dyn Policy + 'm> {
        Box::new(DetachedPolicy {
            model: self.model,
            ranges: self.ranges.clone(),
            sub: self.sub,
            plan: self.policy.clone(),
        })
    }

    fn nominal_return(&self) -> f64 {
        self.nominal_return
    }

    fn rollout_steps(&self) -> u64 {
        self.rollout_steps
    }
}

/// The feedback plan's controls in `state`: the nominal control of the
/// planning step `state` is in, corrected by the gains towards the nominal
/// state there, clamped to the ranges.
fn apply_feedback(
    model: &MjModel,
    ranges: &[[f64; 2]],
    sub: usize,
    p: &FeedbackPlan,
    state: &Data,
    u: &mut [f64],
) {
    let h = sub as f64 * model.opt().timestep;
    let s = ((state.time() - p.start) / h).max(0.0);
    let i = (s.floor() as usize).min(p.controls.len() - 1);
    u.copy_from_slice(&p.controls[i]);
    if i < p.gains.len() && i < p.drift.len() {
        let f = Feedback {
            steps: None,
            gains: &p.gains,
            states: &p.states,
            drift: &p.drift,
            alpha: 0.0,
        };
        f.correct(model, i, (s - i as f64).min(1.0), &Point::of(state), u);
        clamp_to(ranges, u);
    }
}

/// The plan and what applying it needs, apart from the planner.
struct DetachedPolicy<'m> {
    model: &'m MjModel,
    ranges: Vec<[f64; 2]>,
    sub: usize,
    plan: FeedbackPlan,
}

impl Policy for DetachedPolicy<'_> {
    fn action(&self, state: &Data, u: &mut [f64]) {
        apply_feedback(self.model, &self.ranges, self.sub, &self.plan, state, u);
    }
}

fn clamp_to(ranges: &[[f64; 2]], u: &mut [f64]) {
    for (v, &[lo, hi]) in u.iter_mut().zip(ranges) {
        // a range of [0, 0] means "unlimited" to MuJoCo
        if hi > lo {
            *v = v.clamp(lo, hi);
        }
    }
}
