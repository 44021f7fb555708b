//! The Code-as-Policies baseline L2R compares against: instead of a reward,
//! the language model writes an imperative program over motion primitives
//! (`quadruped-baseline`, `manipulator-baseline`), and low-level
//! controllers carry each primitive out.
//!
//! The program is checked and compiled like any lingo program and runs on
//! a thread of its own. Each primitive is a host call that sends a command
//! to the simulation (on the caller's thread) and blocks until the command
//! is done, so a query made after a motion reads the state that motion
//! left — the imperative semantics of the paper's baseline prompts. The
//! program's static operation bound holds as for any program, and the
//! simulated time is bounded by the episode: once it is over, every
//! further command fails and the program stops. The robot then holds its
//! last command until the episode's end, and the task's check judges the
//! recorded trajectory, as it judges a reward program's.
//!
//! Everything is deterministic: the two threads take turns, and the
//! planner (the quadruped's walking) is seeded.

mod manipulator;
mod quadruped;

macro_rules! bundled {
    ($task:literal, $file:literal) => {
        (
            $task,
            $file,
            include_str!(concat!("../../../examples/baselines/", $file)),
        )
    };
}

use std::sync::{mpsc, Arc, Mutex};
use std::time::Instant;

use mujoco_rs::prelude::MjModel;

use super::run::Recorder;
use super::{MpcError, PlannerSettings, RunStats};
use crate::envs::mujoco::tasks::Task;
use crate::envs::mujoco::{Data, MujocoRobot, Reward, Trajectory};
use crate::envs::Robot;
use crate::lang::schema::{FunctionKind, HostArg, Schema};
use crate::runtime::{RewardProgram, RuntimeError};

/// What a host call answers when the episode's time is over.
pub const EPISODE_OVER: &str = "the episode is over";

/// A run of a baseline program.
#[derive(Debug)]
pub struct BaselineRun {
    /// What was simulated: the robot's metrics every control interval.
    pub trajectory: Trajectory,
    /// Figures of the run (planning iterations count the quadruped's
    /// walking only).
    pub stats: RunStats,
    /// Why the program stopped before its last statement, if it did: the
    /// episode ended first, or a primitive failed (e.g. a negative
    /// duration). The trajectory is judged either way.
    pub stopped: Option<String>,
}

/// The bundled baseline programs, under `examples/baselines/`: a task's
/// name, the file, its text.
pub const BUNDLED: &[(&str, &str, &str)] = &[
    bundled!("sit-down", "quadruped_sit_down.rhai"),
    bundled!("face-sunset", "quadruped_face_sunset.rhai"),
    bundled!("spin-fast", "quadruped_spin_fast.rhai"),
    bundled!(
        "lift-front-right-paw",
        "quadruped_lift_front_right_paw.rhai"
    ),
    bundled!("touch-apple", "manipulator_touch_apple.rhai"),
    bundled!("lift-apple", "manipulator_lift_apple.rhai"),
    bundled!("open-drawer", "manipulator_open_drawer.rhai"),
    bundled!("turn-on-faucet", "manipulator_turn_on_faucet.rhai"),
];

/// The bundled baseline program of a task, if there is one: its path
/// (from the repository's root) and text.
pub fn bundled(task: &str) -> Option<(String, &'static str)> {
    BUNDLED
        .iter()
        .find(|(t, _, _)| *t == task)
        .map(|(_, file, text)| (format!("examples/baselines/{file}"), *text))
}

/// How long a baseline episode of `task` lasts by default: as long as the
/// task's bundled reward program plans for, so both methods get the same
/// simulated time.
pub fn episode_seconds(task: &Task) -> Result<f64, MpcError> {
    let spec = RewardProgram::compile(task.program, &task.robot.reward_schema())?.run()?;
    Ok(spec.plans.iter().map(|p| p.duration).sum())
}

/// Run a baseline program for `task` from the start state of `seed`, for
/// `seconds` of simulated time. An error means the program did not check
/// or compile, or the simulation failed; a program that stops early is a
/// result ([`BaselineRun::stopped`]).
pub fn run_baseline(
    task: &Task,
    source: &str,
    seconds: f64,
    settings: &PlannerSettings,
    seed: u64,
) -> Result<BaselineRun, MpcError> {
    if let Some(previous) = task.after {
        return Err(MpcError::Baseline(format!(
            "{} follows {previous}, a reward program's turn, which a baseline run cannot play first",
            task.name
        )));
    }
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(MpcError::Baseline(format!(
            "the episode must last a positive time, not {seconds} s"
        )));
    }
    let robot = task.robot.simulation();
    let model = robot.load()?;
    // Declared before `sim`, which borrows for as long as the planner does.
    let planning;
    let clock = Instant::now();
    let mut sim = Sim::new(robot, &model, seed, seconds);
    let schema = task.robot.baseline_schema();
    let (stopped, iterations, rollout_steps) = match task.robot {
        Robot::Quadruped => {
            planning = super::planning_model(&model, settings);
            let mut exec = quadruped::Executor::new(&model, &planning, robot, settings, seed)?;
            let stopped = serve(source, schema, quadruped::command, &mut sim, |sim, c| {
                exec.serve(sim, c)
            })?;
            exec.hold(&mut sim)?;
            (stopped, exec.iterations, exec.rollout_steps())
        }
        Robot::Manipulator => {
            let mut exec = manipulator::Executor::new(&model, robot)?;
            let stopped = serve(source, schema, manipulator::command, &mut sim, |sim, c| {
                exec.serve(sim, c)
            })?;
            exec.hold(&mut sim)?;
            (stopped, 0, 0)
        }
    };
    let stats = RunStats {
        iterations,
        rollout_steps,
        simulated: sim.data.time(),
        wall: clock.elapsed(),
        ..RunStats::default()
    };
    Ok(BaselineRun {
        trajectory: sim.recorder.finish(),
        stats,
        stopped,
    })
}

/// A command of a primitive, as the simulation thread receives it.
#[derive(Clone, Debug, PartialEq)]
enum Command {
    /// Quadruped: hold a leg's joints at these targets (model convention).
    Joints { leg: usize, angles: [f64; 3] },
    /// Quadruped: walk (torso frame, m/s; yaw rate counter-clockwise).
    Walk { velocity: [f64; 2], yaw_rate: f64 },
    /// Quadruped: face a heading (rad, 0 east).
    Head(f64),
    /// Quadruped: run the motion set so far for this long (s).
    Execute(f64),
    /// Manipulator: move the palm to a point (m, world frame).
    MoveTo([f64; 3]),
    /// Manipulator: open the hand.
    Open,
    /// Manipulator: close the hand.
    Close,
    /// Manipulator: where an object is (index into its object names).
    ObjectPosition(usize),
    /// Manipulator: an articulated joint's opening (index into its joints).
    JointPosition(usize),
    /// Manipulator: open the hand and go back to the rest position.
    Reset,
}

/// What a command answers: a value (up to three numbers) or a message
/// that fails the host call.
type Reply = Result<[f64; 3], String>;

/// Turns a host call into a command: the primitive's name and arguments.
type Parse = fn(&str, &[HostArg<'_>]) -> Result<Command, String>;

/// The program's end of the channel pair.
struct Link {
    commands: mpsc::Sender<Command>,
    replies: mpsc::Receiver<Reply>,
}

/// A number argument (integers count).
fn number(args: &[HostArg<'_>], k: usize, what: &str) -> Result<f64, String> {
    match args.get(k) {
        Some(HostArg::Float(x)) if x.is_finite() => Ok(*x),
        Some(HostArg::Int(i)) => Ok(*i as f64),
        Some(HostArg::Float(x)) => Err(format!("{what} is {x}, not a finite number")),
        _ => Err(format!("{what} is missing")),
    }
}

/// A 3-vector argument.
fn vec3(args: &[HostArg<'_>], k: usize, what: &str) -> Result<[f64; 3], String> {
    match args.get(k) {
        Some(HostArg::Vec(v)) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => {
            Ok([v[0], v[1], v[2]])
        }
        Some(HostArg::Vec(v)) => Err(format!("{what} is {v:?}, not three finite numbers")),
        _ => Err(format!("{what} is missing")),
    }
}

/// An entity-name argument, as its index in `names`.
fn entity(args: &[HostArg<'_>], k: usize, names: &[&str]) -> Result<usize, String> {
    match args.get(k) {
        Some(HostArg::Name(n)) => names
            .iter()
            .position(|m| m == n)
            .ok_or_else(|| format!("`{n}` is not one of {}", names.join(", "))),
        _ => Err("a name is missing".into()),
    }
}

/// Bind every host primitive of `schema` to a closure that sends its
/// command over `link` and waits for the reply.
fn bind(schema: &mut Schema, link: &Arc<Mutex<Link>>, parse: Parse) -> Result<(), MpcError> {
    let names: Vec<String> = schema
        .functions
        .iter()
        .filter(|f| f.kind == FunctionKind::Host)
        .map(|f| f.name.clone())
        .collect();
    for name in names {
        let link = link.clone();
        let primitive = name.clone();
        schema
            .bind_host(
                &name,
                Arc::new(move |args: &[HostArg<'_>], out: &mut [f64]| {
                    let command = parse(&primitive, args)?;
                    let link = link.lock().map_err(|_| "the simulation stopped")?;
                    link.commands
                        .send(command)
                        .map_err(|_| "the simulation stopped")?;
                    let value = link
                        .replies
                        .recv()
                        .map_err(|_| "the simulation stopped")??;
                    let n = out.len().min(3);
                    out[..n].copy_from_slice(&value[..n]);
                    Ok(())
                }),
            )
            .map_err(|e| MpcError::Baseline(e.to_string()))?;
    }
    Ok(())
}

/// Run the program on its own thread and serve its commands with
/// `execute` until it ends. Returns why it stopped early, if it did.
fn serve<'m>(
    source: &str,
    mut schema: Schema,
    parse: Parse,
    sim: &mut Sim<'m>,
    mut execute: impl FnMut(&mut Sim<'m>, Command) -> Result<Reply, MpcError>,
) -> Result<Option<String>, MpcError> {
    let (commands, inbox) = mpsc::channel();
    let (answer, replies) = mpsc::channel();
    let link = Arc::new(Mutex::new(Link { commands, replies }));
    bind(&mut schema, &link, parse)?;
    // The schema's closures now hold the program's only ends of the
    // channels: when the program thread drops them, `inbox` closes.
    drop(link);
    std::thread::scope(|scope| {
        let program = scope.spawn(move || -> Result<(), RuntimeError> {
            let compiled = RewardProgram::compile(source, &schema)?;
            drop(schema);
            compiled.run().map(|_| ())
        });
        let mut failure = None;
        while let Ok(command) = inbox.recv() {
            let reply = if failure.is_some() {
                Err("the simulation failed".to_string())
            } else if sim.over() {
                Err(EPISODE_OVER.to_string())
            } else {
                match execute(sim, command) {
                    Ok(reply) => reply,
                    Err(e) => {
                        failure = Some(e);
                        Err("the simulation failed".to_string())
                    }
                }
            };
            // The program may have stopped between its send and this
            // reply only by panicking, which `join` reports.
            let _ = answer.send(reply);
        }
        let ended = program
            .join()
            .map_err(|_| MpcError::Baseline("the program's thread panicked".into()))?;
        if let Some(e) = failure {
            return Err(e);
        }
        match ended {
            Ok(()) => Ok(None),
            Err(RuntimeError::Exec(e)) => Ok(Some(if sim.over() {
                EPISODE_OVER.to_string()
            } else {
                e.to_string()
            })),
            Err(e) => Err(MpcError::Program(e)),
        }
    })
}

/// The simulation a baseline program drives, and its recording.
struct Sim<'m> {
    model: &'m MjModel,
    data: Data<'m>,
    recorder: Recorder<'m>,
    /// Recorded rows carry no reward terms: there is no reward.
    none: Reward,
    /// Physics steps per control interval.
    interval: usize,
    /// When the episode ends (s).
    end: f64,
}

/// How often the low-level controllers act and the trajectory records:
/// every 20 ms, the planner's control interval.
const CONTROL_INTERVAL: f64 = 0.02;

impl<'m> Sim<'m> {
    fn new(robot: &'static dyn MujocoRobot, model: &'m MjModel, seed: u64, seconds: f64) -> Self {
        let mut data = mujoco_rs::prelude::MjData::new(model);
        robot.reset(model, &mut data, seed);
        let none = Reward::default();
        let recorder = Recorder::new(robot, std::slice::from_ref(&none));
        let interval = (CONTROL_INTERVAL / model.opt().timestep).round().max(1.0) as usize;
        Sim {
            model,
            data,
            recorder,
            none,
            interval,
            end: seconds,
        }
    }

    /// Whether the episode's time is up.
    fn over(&self) -> bool {
        self.data.time() >= self.end - 1e-9
    }

    /// One control interval, recorded: before each physics step, `act`
    /// writes the controls for the state.
    fn interval(&mut self, mut act: impl FnMut(&Data<'m>, &mut [f64])) -> Result<(), MpcError> {
        let mut u = self.data.ctrl().to_vec();
        for _ in 0..self.interval {
            act(&self.data, &mut u);
            self.data.ctrl_mut().copy_from_slice(&u);
            self.data.step();
        }
        self.recorder.record(self.model, &self.data, 0, &self.none)
    }
}
