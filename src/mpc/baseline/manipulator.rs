//! The manipulator's primitives: the palm moved by resolved-rate inverse
//! kinematics on the arm's position servos, the hand opened and closed by
//! its finger servos, and queries read from the simulation as it stands.

use mujoco_rs::prelude::{MjModel, MjtObjBase};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::{entity, vec3, Command, Reply, Sim};
use crate::envs::manipulator::{JOINTS, OBJECTS};
use crate::envs::mujoco::{Data, MujocoError, MujocoRobot};
use crate::lang::schema::HostArg;
use crate::mpc::MpcError;

/// Arm joints (the first seven actuators).
const ARM: usize = 7;

/// The palm's top speed (m/s): a third of the Panda's Cartesian limit
/// (1.7 m/s), faster than the 0.3 m/s above which L2R's sim-to-real
/// regulariser starts to penalise, since the planner is not bound by it
/// either: at 0.3 m/s the baseline's lift-apple program spends 2 s of the
/// task's 6 s on its first move.
const PALM_SPEED: f64 = 0.5;

/// A move is done when the palm is this close to its target (m) ...
const REACHED: f64 = 0.01;
/// ... for this many control intervals in a row (60 ms). A target out of
/// reach (inside the table or the apple, say) ends the move where the palm
/// stalls: once the goal has arrived, the palm moving less than
/// [`STALLED`] over [`STALL_INTERVALS`] — as a real arm controller reports
/// a blocked motion — or at the latest after [`MOVE_TIMEOUT`].
const SETTLED_INTERVALS: usize = 3;
/// How far the palm must move (m) over [`STALL_INTERVALS`] (0.2 s) not to
/// count as stalled: 1 cm/s.
const STALLED: f64 = 0.002;
const STALL_INTERVALS: usize = 10;
/// Longest a move lasts (s): 1 m at [`PALM_SPEED`] with time to settle.
const MOVE_TIMEOUT: f64 = 4.0;
/// How long opening or closing the hand takes (s): the finger servos
/// (kp 3, 2 N·m) close an unloaded hand in about 0.3 s.
const HAND_SECONDS: f64 = 0.6;

/// Damping of the least-squares inverse (m): keeps joint steps bounded
/// near singular poses at the cost of a slower approach there.
const DAMPING: f64 = 0.05;
/// Pull of the arm's redundant joint motion back to the start pose per
/// control interval: without it, the seventh degree of freedom drifts.
const POSTURE_GAIN: f64 = 0.05;

/// Flexion of a closed hand, as a fraction of each flexion joint's range
/// above its lower end; the thumb turns to oppose the fingers.
const CLOSED_FRACTION: f64 = 0.8;
const THUMB_OPPOSED: f64 = 0.9;

/// A primitive call as a command.
pub(super) fn command(name: &str, args: &[HostArg<'_>]) -> Result<Command, String> {
    Ok(match name {
        "end_effector_to" => Command::MoveTo(vec3(args, 0, "position_obj")?),
        "end_effector_open" => Command::Open,
        "end_effector_close" => Command::Close,
        "get_object_position" => Command::ObjectPosition(entity(args, 0, &OBJECTS)?),
        "get_normalized_joint_position" => Command::JointPosition(entity(args, 0, &JOINTS)?),
        "reset" => Command::Reset,
        other => return Err(format!("`{other}` is not a manipulator primitive")),
    })
}

/// The manipulator's side of a baseline run.
pub(super) struct Executor<'m> {
    robot: &'static dyn MujocoRobot,
    model: &'m MjModel,
    palm: usize,
    sites: Vec<usize>,
    /// The metric column of each articulated joint's opening.
    fractions: Vec<usize>,
    /// qpos and dof addresses and control ranges of the arm's joints.
    arm_qpos: [usize; ARM],
    arm_dof: [usize; ARM],
    arm_range: [[f64; 2]; ARM],
    /// The start pose the redundant motion is pulled back to.
    home: [f64; ARM],
    /// Where the palm is held (m).
    goal: Vector3<f64>,
    /// The hand's targets (the actuators after the arm's).
    hand: Vec<f64>,
    open: Vec<f64>,
    closed: Vec<f64>,
    metrics: Vec<f64>,
}

fn find(
    model: &MjModel,
    kind: MjtObjBase,
    name: &str,
    what: &'static str,
) -> Result<usize, MpcError> {
    model.name_to_id(kind, name).ok_or_else(|| {
        MpcError::Robot(MujocoError::UnknownName {
            robot: "manipulator",
            kind: what,
            name: name.into(),
        })
    })
}

impl<'m> Executor<'m> {
    pub fn new(model: &'m MjModel, robot: &'static dyn MujocoRobot) -> Result<Self, MpcError> {
        let sites = OBJECTS
            .iter()
            .map(|o| find(model, MjtObjBase::mjOBJ_SITE, o, "site"))
            .collect::<Result<Vec<_>, _>>()?;
        let names = robot.metric_names();
        let fractions = JOINTS
            .iter()
            .map(|j| {
                let metric = format!("{j}_fraction");
                names.iter().position(|n| *n == metric).ok_or_else(|| {
                    MpcError::Robot(MujocoError::UnknownMetric {
                        name: metric,
                        known: names.join(", "),
                    })
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let (mut arm_qpos, mut arm_dof, mut arm_range) = ([0; ARM], [0; ARM], [[0.0; 2]; ARM]);
        for k in 0..ARM {
            let j = find(
                model,
                MjtObjBase::mjOBJ_JOINT,
                &format!("joint{}", k + 1),
                "joint",
            )?;
            arm_qpos[k] = model.jnt_qposadr()[j] as usize;
            arm_dof[k] = model.jnt_dofadr()[j] as usize;
            // The servos' control ranges are the joint limits (the joints
            // themselves carry none).
            arm_range[k] = model.actuator_ctrlrange()[k];
        }
        let initial = robot.initial_controls(model)?;
        let mut home = [0.0; ARM];
        home.copy_from_slice(&initial[..ARM]);
        let open = initial[ARM..].to_vec();
        let mut closed = open.clone();
        let nu = model.ffi().nu as usize;
        for a in ARM..nu {
            let name = model
                .id_to_name(MjtObjBase::mjOBJ_ACTUATOR, a)
                .unwrap_or_default()
                .to_string();
            let [lo, hi] = model.actuator_ctrlrange()[a];
            closed[a - ARM] = if name == "thumb_rotation" {
                THUMB_OPPOSED.clamp(lo, hi)
            } else if name.ends_with("abduction") {
                open[a - ARM]
            } else {
                lo + CLOSED_FRACTION * (hi - lo)
            };
        }
        Ok(Executor {
            robot,
            model,
            palm: sites[0],
            sites,
            fractions,
            arm_qpos,
            arm_dof,
            arm_range,
            home,
            goal: Vector3::zeros(),
            hand: open.clone(),
            open,
            closed,
            metrics: Vec::new(),
        })
    }

    pub fn serve(&mut self, sim: &mut Sim<'m>, command: Command) -> Result<Reply, MpcError> {
        if self.goal == Vector3::zeros() {
            self.goal = self.palm_position(&sim.data);
        }
        match command {
            Command::MoveTo(p) => self.move_to(sim, Vector3::from(p))?,
            Command::Open => self.hand_to(sim, self.open.clone())?,
            Command::Close => self.hand_to(sim, self.closed.clone())?,
            Command::Reset => {
                self.hand_to(sim, self.open.clone())?;
                let rest = sim.data.site_xpos()[self.sites[OBJECTS.len() - 1]];
                self.move_to(sim, Vector3::from(rest))?;
            }
            Command::ObjectPosition(i) => return Ok(Ok(sim.data.site_xpos()[self.sites[i]])),
            Command::JointPosition(j) => {
                self.robot.metrics(self.model, &sim.data, &mut self.metrics);
                let f = self.metrics.get(self.fractions[j]).copied().unwrap_or(f64::NAN);
                return Ok(Ok([f, 0.0, 0.0]));
            }
            other => {
                return Ok(Err(format!(
                    "{other:?} is not a manipulator command (a bug: the schema and the executor disagree)"
                )))
            }
        }
        Ok(Ok([0.0; 3]))
    }

    /// After the program: hold the palm and the hand until the episode's end.
    pub fn hold(&mut self, sim: &mut Sim<'m>) -> Result<(), MpcError> {
        if self.goal == Vector3::zeros() {
            self.goal = self.palm_position(&sim.data);
        }
        let rest = sim.end - sim.data.time();
        self.hold_for(sim, rest)
    }

    fn palm_position(&self, data: &Data<'m>) -> Vector3<f64> {
        Vector3::from(data.site_xpos()[self.palm])
    }

    /// Move the palm's goal towards `target` at [`PALM_SPEED`] until the
    /// palm is there or the move times out.
    fn move_to(&mut self, sim: &mut Sim<'m>, target: Vector3<f64>) -> Result<(), MpcError> {
        let deadline = sim.data.time() + MOVE_TIMEOUT;
        let step = PALM_SPEED * super::CONTROL_INTERVAL;
        let mut settled = 0;
        // The palm's positions since the goal arrived at the target.
        let mut since_arrival: Vec<Vector3<f64>> = Vec::new();
        while !sim.over() && sim.data.time() < deadline - 1e-9 {
            let to_go = target - self.goal;
            self.goal += if to_go.norm() > step {
                to_go * (step / to_go.norm())
            } else {
                to_go
            };
            self.track(sim)?;
            let palm = self.palm_position(&sim.data);
            if (target - palm).norm() < REACHED {
                settled += 1;
                if settled == SETTLED_INTERVALS {
                    break;
                }
            } else {
                settled = 0;
            }
            if self.goal == target {
                since_arrival.push(palm);
                let n = since_arrival.len();
                if n > STALL_INTERVALS
                    && (palm - since_arrival[n - 1 - STALL_INTERVALS]).norm() < STALLED
                {
                    break;
                }
            }
        }
        Ok(())
    }

    /// Move the finger targets to `to` along a ramp over two thirds of
    /// [`HAND_SECONDS`], then hold: a step to the closed pose flicks a
    /// small object out of the hand (the apple, in lift-apple, flew 0.27 m
    /// up and off the table).
    fn hand_to(&mut self, sim: &mut Sim<'m>, to: Vec<f64>) -> Result<(), MpcError> {
        let from = self.hand.clone();
        let ramp = (HAND_SECONDS * 2.0 / 3.0 / super::CONTROL_INTERVAL).round() as usize;
        for k in 1..=ramp {
            if sim.over() {
                return Ok(());
            }
            let a = k as f64 / ramp as f64;
            for (h, (f, t)) in self.hand.iter_mut().zip(from.iter().zip(&to)) {
                *h = f + a * (t - f);
            }
            self.track(sim)?;
        }
        self.hold_for(sim, HAND_SECONDS / 3.0)
    }

    fn hold_for(&mut self, sim: &mut Sim<'m>, seconds: f64) -> Result<(), MpcError> {
        let until = sim.data.time() + seconds;
        while !sim.over() && sim.data.time() < until - 1e-9 {
            self.track(sim)?;
        }
        Ok(())
    }

    /// One control interval towards the palm's goal: the arm's targets are
    /// its joints now plus the damped least-squares step that closes the
    /// palm's error, plus the pull of the redundant motion to `home`.
    fn track(&mut self, sim: &mut Sim<'m>) -> Result<(), MpcError> {
        let data = &sim.data;
        let error = self.goal - self.palm_position(data);
        let (jacp, _) = data.jac_site(true, false, self.palm);
        let nv = self.model.ffi().nv as usize;
        let j = SMatrix::<f64, 3, ARM>::from_fn(|r, c| jacp[r * nv + self.arm_dof[c]]);
        let jjt = j * j.transpose() + Matrix3::identity() * DAMPING * DAMPING;
        let inverse = j.transpose()
            * jjt.try_inverse().ok_or(MpcError::Baseline(
                "the arm's Jacobian is degenerate".into(),
            ))?;
        let q = SVector::<f64, ARM>::from_fn(|k, _| data.qpos()[self.arm_qpos[k]]);
        let home = SVector::<f64, ARM>::from(self.home);
        let null = SMatrix::<f64, ARM, ARM>::identity() - inverse * j;
        let target = q + inverse * error + null * (home - q) * POSTURE_GAIN;
        let mut u = [0.0; ARM];
        for k in 0..ARM {
            let [lo, hi] = self.arm_range[k];
            u[k] = target[k].clamp(lo, hi);
        }
        let hand = &self.hand;
        sim.interval(|_, controls| {
            controls[..ARM].copy_from_slice(&u);
            controls[ARM..].copy_from_slice(hand);
        })
    }
}
