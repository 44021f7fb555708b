//! The five Panda tasks on rapier, for the Gymnasium envs in
//! `python/lingo/envs.py`: one env stepped from Python, and a vector of
//! envs stepped on Rust threads with the GIL released.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use lingo::envs::panda::env::{ControlMode, EnvError, Observation, PandaEnv as Env, RewardType};
use lingo::envs::panda::task::Task;

use crate::errors::LingoError;
use crate::values;

fn task(name: &str) -> PyResult<Task> {
    Task::parse(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "unknown Panda task `{name}`; one of PandaReach, PandaPush, PandaSlide, PandaPickAndPlace, PandaStack"
        ))
    })
}

fn modes(reward_type: &str, control_type: &str) -> PyResult<(RewardType, ControlMode)> {
    let reward = match reward_type {
        "sparse" => RewardType::Sparse,
        "dense" => RewardType::Dense,
        other => {
            return Err(PyValueError::new_err(format!(
                "reward_type `{other}`: \"sparse\" or \"dense\""
            )))
        }
    };
    let control = match control_type {
        "ee" => ControlMode::EndEffector,
        "joints" => ControlMode::Joints,
        other => {
            return Err(PyValueError::new_err(format!(
                "control_type `{other}`: \"ee\" or \"joints\""
            )))
        }
    };
    Ok((reward, control))
}

fn env_error(e: EnvError) -> PyErr {
    match e {
        EnvError::Action(_) => PyValueError::new_err(e.to_string()),
        _ => LingoError::new_err(e.to_string()),
    }
}

fn f32s<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f32>> {
    PyArray1::from_vec(py, v.iter().map(|&x| x as f32).collect())
}

/// panda_gym's dict observation, float32 as its spaces are.
fn obs_dict<'py>(py: Python<'py>, o: &Observation) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("observation", f32s(py, &o.observation))?;
    d.set_item("achieved_goal", f32s(py, &o.achieved_goal))?;
    d.set_item("desired_goal", f32s(py, &o.desired_goal))?;
    Ok(d)
}

/// One Panda task on rapier (the native half of `lingo.envs.PandaEnv`).
#[pyclass(module = "lingo")]
pub struct PandaEnv {
    env: Env,
    action: Vec<f64>,
}

#[pymethods]
impl PandaEnv {
    #[new]
    #[pyo3(signature = (task_name, reward_type = "sparse", control_type = "ee"))]
    fn new(task_name: &str, reward_type: &str, control_type: &str) -> PyResult<PandaEnv> {
        let (reward, control) = modes(reward_type, control_type)?;
        let env = Env::new(task(task_name)?, reward, control);
        let action = vec![0.0; env.action_dim()];
        Ok(PandaEnv { env, action })
    }

    /// Start an episode from `seed` (the same seed, the same episode).
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<(Bound<'py, PyDict>, bool)> {
        let (obs, info) = self.env.reset(Some(seed));
        Ok((obs_dict(py, &obs)?, info.is_success))
    }

    /// One control step: (obs, reward, terminated, truncated, is_success).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyDict>, f64, bool, bool, bool)> {
        if let Err(m) = values::fill(action, &mut self.action) {
            return Err(PyValueError::new_err(format!(
                "the action {}",
                m.describe(self.action.len())
            )));
        }
        let s = self.env.step(&self.action).map_err(env_error)?;
        Ok((
            obs_dict(py, &s.obs)?,
            s.reward,
            s.terminated,
            s.truncated,
            s.info.is_success,
        ))
    }

    /// The reward of achieved goals against desired ones, one per row of
    /// two `(N, goal_dim)` float arrays (what hindsight relabelling asks).
    fn compute_rewards<'py>(
        &self,
        py: Python<'py>,
        achieved: PyReadonlyArray2<'py, f64>,
        desired: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if achieved.shape() != desired.shape() {
            return Err(PyValueError::new_err(
                "achieved and desired goals differ in shape",
            ));
        }
        let (a, d) = (achieved.as_array(), desired.as_array());
        let rewards = a
            .rows()
            .into_iter()
            .zip(d.rows())
            .map(|(a, d)| self.env.compute_reward(&a.to_vec(), &d.to_vec()))
            .collect();
        Ok(PyArray1::from_vec(py, rewards))
    }

    #[getter]
    fn observation_dim(&self) -> usize {
        self.env.observation_dim()
    }
    #[getter]
    fn action_dim(&self) -> usize {
        self.env.action_dim()
    }
    #[getter]
    fn goal_dim(&self) -> usize {
        self.env.task().goal_dim()
    }
    #[getter]
    fn max_steps(&self) -> usize {
        self.env.task().max_steps()
    }
    #[getter]
    fn distance_threshold(&self) -> f64 {
        self.env.task().threshold()
    }
}

/// N copies of one task stepped together on Rust threads (the native half
/// of `lingo.envs.PandaVectorEnv`). An episode that ends is reset at once
/// with the next seed of its sequence; its last observation is returned
/// apart.
#[pyclass(module = "lingo")]
pub struct PandaVecEnv {
    envs: Vec<Env>,
    /// Episodes each env has started (its next seed's index).
    episodes: Vec<u64>,
    base_seed: u64,
}

struct Stepped {
    obs: Observation,
    last: Option<Observation>,
    reward: f64,
    terminated: bool,
    truncated: bool,
    success: bool,
}

impl PandaVecEnv {
    fn seed(&self, i: usize, episode: u64) -> u64 {
        seed_of(self.base_seed, self.envs.len(), i, episode)
    }
}

fn seed_of(base: u64, n: usize, i: usize, episode: u64) -> u64 {
    base.wrapping_add(episode.wrapping_mul(n as u64))
        .wrapping_add(i as u64)
}

fn batch<'py>(py: Python<'py>, rows: &[&Observation]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = rows.len();
    for (key, get) in [
        (
            "observation",
            (|o: &Observation| &o.observation) as fn(&Observation) -> &Vec<f64>,
        ),
        ("achieved_goal", |o| &o.achieved_goal),
        ("desired_goal", |o| &o.desired_goal),
    ] {
        let width = rows.first().map_or(0, |o| get(o).len());
        let flat: Vec<f32> = rows
            .iter()
            .flat_map(|o| get(o).iter().map(|&x| x as f32))
            .collect();
        d.set_item(key, PyArray1::from_vec(py, flat).reshape([n, width])?)?;
    }
    Ok(d)
}

#[pymethods]
impl PandaVecEnv {
    #[new]
    #[pyo3(signature = (task_name, num_envs, reward_type = "sparse", control_type = "ee"))]
    fn new(
        task_name: &str,
        num_envs: usize,
        reward_type: &str,
        control_type: &str,
    ) -> PyResult<PandaVecEnv> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1"));
        }
        let (reward, control) = modes(reward_type, control_type)?;
        let t = task(task_name)?;
        Ok(PandaVecEnv {
            envs: (0..num_envs)
                .map(|_| Env::new(t, reward, control))
                .collect(),
            episodes: vec![0; num_envs],
            base_seed: 0,
        })
    }

    /// Reset every env; env `i` starts from seed `seed + i`, and its later
    /// episodes from `seed + i + k * num_envs`.
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyAny>)> {
        self.base_seed = seed;
        self.episodes.fill(1);
        let seeds: Vec<u64> = (0..self.envs.len()).map(|i| self.seed(i, 0)).collect();
        let resets: Vec<(Observation, bool)> = py.detach(|| {
            self.envs
                .par_iter_mut()
                .zip(seeds)
                .map(|(e, s)| {
                    let (o, info) = e.reset(Some(s));
                    (o, info.is_success)
                })
                .collect()
        });
        let rows: Vec<&Observation> = resets.iter().map(|(o, _)| o).collect();
        let success: Vec<bool> = resets.iter().map(|(_, s)| *s).collect();
        Ok((
            batch(py, &rows)?,
            PyArray1::from_vec(py, success).into_any(),
        ))
    }

    /// Step every env with its row of `actions` `(num_envs, action_dim)`:
    /// (obs, rewards, terminated, truncated, is_success, final_obs, done),
    /// where `final_obs` holds each ended episode's last observation (the
    /// others' rows repeat `obs`) and `done` marks them.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyDict>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyDict>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let (n, a) = (self.envs.len(), self.envs[0].action_dim());
        let mut flat = vec![0.0; n * a];
        if let Err(m) = values::fill_any_shape(actions, &mut flat) {
            return Err(PyValueError::new_err(format!(
                "actions are ({n}, {a}): the batch {}",
                m.describe(n * a)
            )));
        }
        let (base, episodes) = (self.base_seed, &mut self.episodes);
        let results: Result<Vec<Stepped>, EnvError> = py.detach(|| {
            self.envs
                .par_iter_mut()
                .zip(episodes.par_iter_mut())
                .zip(flat.par_chunks(a))
                .enumerate()
                .map(|(i, ((env, episode), action))| {
                    let s = env.step(action)?;
                    let mut out = Stepped {
                        obs: s.obs,
                        last: None,
                        reward: s.reward,
                        terminated: s.terminated,
                        truncated: s.truncated,
                        success: s.info.is_success,
                    };
                    if s.terminated || s.truncated {
                        let (obs, _) = env.reset(Some(seed_of(base, n, i, *episode)));
                        *episode += 1;
                        out.last = Some(std::mem::replace(&mut out.obs, obs));
                    }
                    Ok(out)
                })
                .collect()
        });
        let results = results.map_err(env_error)?;
        let obs: Vec<&Observation> = results.iter().map(|r| &r.obs).collect();
        let last: Vec<&Observation> = results
            .iter()
            .map(|r| r.last.as_ref().unwrap_or(&r.obs))
            .collect();
        Ok((
            batch(py, &obs)?,
            PyArray1::from_vec(py, results.iter().map(|r| r.reward).collect()),
            PyArray1::from_vec(py, results.iter().map(|r| r.terminated).collect()),
            PyArray1::from_vec(py, results.iter().map(|r| r.truncated).collect()),
            PyArray1::from_vec(py, results.iter().map(|r| r.success).collect()),
            batch(py, &last)?,
            PyArray1::from_vec(py, results.iter().map(|r| r.last.is_some()).collect()),
        ))
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.envs.len()
    }
    #[getter]
    fn observation_dim(&self) -> usize {
        self.envs[0].observation_dim()
    }
    #[getter]
    fn action_dim(&self) -> usize {
        self.envs[0].action_dim()
    }
    #[getter]
    fn goal_dim(&self) -> usize {
        self.envs[0].task().goal_dim()
    }
}
