//! The quadruped's primitives: joint targets held by the legs' position
//! servos, and walking or turning by the planner with a fixed locomotion
//! reward (the quadruped's own torso terms: height, level torso, the
//! commanded velocity and heading or yaw rate), as a Code-as-Policies
//! system calls a locomotion controller it did not write.

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use mujoco_rs::prelude::MjModel;

use super::{entity, number, vec3, Command, Reply, Sim};
use crate::envs::mujoco::{MujocoRobot, Reward};
use crate::envs::quadruped::FEET;
use crate::lang::compile::ArgValue;
use crate::lang::schema::HostArg;
use crate::mpc::{planner, MpcError, Planner, PlannerSettings};
use crate::runtime::{Plan, TermCall};

/// The torso height the walking reward keeps (m): the standing height.
const WALK_HEIGHT: f64 = 0.3;

/// `execute_plan`'s duration when the program gives none (s), as in the
/// baseline prompt.
const DEFAULT_PLAN_SECONDS: f64 = 10.0;

/// A leg's joint targets from the prompt's convention to the model's.
///
/// The prompt measures the hip from the upper leg pointing backward along
/// the torso (π/2 straight down) and the knee from the lower leg folded
/// onto the upper (π straight); the model's hip is 0 straight down and
/// positive backward, its knee 0 straight and negative bent; abduction
/// positive is outward in the prompt, towards +y (left) in the model.
///
/// The prompt's standing front leg [0, 1, 1.5] is the model's
/// [0, 0.57, −1.64], within 0.25 rad of its standing keyframe (hips 0.8,
/// knees −1.6); its back leg [0, 0.75, 1.5] is [0, 0.82, −1.64].
fn prompt_to_model(leg: usize, [abduction, hip, knee]: [f64; 3]) -> [f64; 3] {
    let left = FEET[leg].ends_with("left");
    [
        if left { abduction } else { -abduction },
        FRAC_PI_2 - hip,
        knee - PI,
    ]
}

/// A primitive call as a command.
pub(super) fn command(name: &str, args: &[HostArg<'_>]) -> Result<Command, String> {
    Ok(match name {
        "set_target_joint_angles" => {
            let leg = entity(args, 0, &FEET)?;
            let angles = vec3(args, 1, "target_joint_angles")?;
            Command::Joints {
                leg,
                angles: prompt_to_model(leg, angles),
            }
        }
        "walk" => Command::Walk {
            velocity: [
                number(args, 0, "forward_speed")?,
                number(args, 1, "sideway_speed")?,
            ],
            // The prompt's positive turning is to the right (clockwise
            // seen from above); the model's yaw rate is counter-clockwise.
            yaw_rate: -number(args, 2, "turning_speed")?,
        },
        "head_towards" => Command::Head(number(args, 0, "heading_direction")?),
        "execute_plan" => {
            let seconds = match args.first() {
                None => DEFAULT_PLAN_SECONDS,
                Some(_) => number(args, 0, "plan_duration")?,
            };
            if seconds <= 0.0 {
                return Err(format!("plan_duration must be positive, not {seconds}"));
            }
            Command::Execute(seconds)
        }
        other => return Err(format!("`{other}` is not a quadruped primitive")),
    })
}

/// How the torso's yaw is commanded while walking.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Yaw {
    Heading(f64),
    Rate(f64),
}

/// What the legs do when a plan runs.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Motion {
    /// Hold the joint targets.
    Joints,
    /// Walk: torso velocity (torso frame) and yaw.
    Walk { velocity: [f64; 2], yaw: Yaw },
}

/// The quadruped's side of a baseline run.
pub(super) struct Executor<'m> {
    robot: &'static dyn MujocoRobot,
    model: &'m MjModel,
    planner: Box<dyn Planner<'m> + Send + 'm>,
    /// Joint targets, in actuator order (model convention).
    targets: Vec<f64>,
    ranges: Vec<[f64; 2]>,
    /// The motion set so far; `execute_plan` runs it.
    motion: Motion,
    /// The walking reward of `motion`, built when first run.
    reward: Option<Reward>,
    /// Planning iterations run.
    pub iterations: u64,
}

impl<'m> Executor<'m> {
    pub fn new(
        model: &'m MjModel,
        planning: &'m MjModel,
        robot: &'static dyn MujocoRobot,
        settings: &PlannerSettings,
        seed: u64,
    ) -> Result<Self, MpcError> {
        let targets = robot.initial_controls(model)?;
        let planner = planner(planning, settings, &targets, seed)?;
        Ok(Executor {
            robot,
            model,
            planner,
            ranges: model.actuator_ctrlrange().to_vec(),
            targets,
            motion: Motion::Joints,
            reward: None,
            iterations: 0,
        })
    }

    /// Planner rollouts' physics steps.
    pub fn rollout_steps(&self) -> u64 {
        self.planner.rollout_steps()
    }

    pub fn serve(&mut self, sim: &mut Sim<'m>, command: Command) -> Result<Reply, MpcError> {
        match command {
            Command::Joints { leg, angles } => {
                for (k, a) in angles.into_iter().enumerate() {
                    let i = 3 * leg + k;
                    let [lo, hi] = self.ranges[i];
                    self.targets[i] = a.clamp(lo, hi);
                }
                self.set(Motion::Joints);
            }
            Command::Walk { velocity, yaw_rate } => {
                // A heading set before in this motion gives way: the
                // reward has either a heading or a yaw rate.
                self.set(Motion::Walk {
                    velocity,
                    yaw: Yaw::Rate(yaw_rate),
                });
            }
            Command::Head(heading) => {
                let velocity = match self.motion {
                    Motion::Walk { velocity, .. } => velocity,
                    Motion::Joints => [0.0, 0.0],
                };
                self.set(Motion::Walk {
                    velocity,
                    yaw: Yaw::Heading(heading),
                });
            }
            Command::Execute(seconds) => {
                let until = sim.data.time() + seconds;
                self.run_until(sim, until)?;
            }
            other => {
                return Ok(Err(format!(
                    "{other:?} is not a quadruped command (a bug: the schema and the executor disagree)"
                )))
            }
        }
        Ok(Ok([0.0; 3]))
    }

    /// After the program: the last motion until the episode's end.
    pub fn hold(&mut self, sim: &mut Sim<'m>) -> Result<(), MpcError> {
        self.run_until(sim, sim.end)
    }

    fn set(&mut self, motion: Motion) {
        if motion != self.motion {
            self.motion = motion;
            self.reward = None;
        }
    }

    fn run_until(&mut self, sim: &mut Sim<'m>, until: f64) -> Result<(), MpcError> {
        while sim.data.time() < until.min(sim.end) - 1e-9 {
            match self.motion {
                Motion::Joints => {
                    let targets = &self.targets;
                    sim.interval(|_, u| u.copy_from_slice(targets))?;
                }
                Motion::Walk { velocity, yaw } => {
                    if self.reward.is_none() {
                        let plan = walking_plan(velocity, yaw);
                        self.reward = Some(self.robot.reward(self.model, &plan)?);
                    }
                    let reward = self.reward.as_ref().expect("built above");
                    self.planner.iterate(&sim.data, reward)?;
                    self.iterations += 1;
                    let planner = &self.planner;
                    sim.interval(|data, u| planner.action(data, u))?;
                }
            }
        }
        Ok(())
    }
}

/// The quadruped-reward plan of a walking command: the torso at standing
/// height and level, the commanded velocity, and the heading or yaw rate.
fn walking_plan(velocity: [f64; 2], yaw: Yaw) -> Plan {
    let (heading, rate) = match yaw {
        Yaw::Heading(h) => (ArgValue::Float(h), ArgValue::Unset),
        Yaw::Rate(w) => (ArgValue::Unset, ArgValue::Float(w)),
    };
    let args = vec![
        ("target_torso_height".into(), ArgValue::Float(WALK_HEIGHT)),
        ("target_torso_pitch".into(), ArgValue::Float(0.0)),
        ("target_torso_roll".into(), ArgValue::Float(0.0)),
        ("target_torso_location_xy".into(), ArgValue::Unset),
        (
            "target_torso_velocity_xy".into(),
            ArgValue::Vec(velocity.to_vec()),
        ),
        ("target_torso_heading".into(), heading),
        ("target_turning_speed".into(), rate),
    ];
    Plan {
        terms: Arc::from(vec![TermCall {
            function: "set_torso_targets".into(),
            args,
        }]),
        duration: 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_prompts_standing_pose_is_near_the_models() {
        // The model's standing keyframe: hips 0.8, knees −1.6.
        let front = prompt_to_model(2, [0.0, 1.0, 1.5]);
        let back = prompt_to_model(3, [0.0, 0.75, 1.5]);
        assert!((front[1] - 0.8).abs() < 0.25 && (front[2] + 1.6).abs() < 0.1);
        assert!((back[1] - 0.8).abs() < 0.05 && (back[2] + 1.6).abs() < 0.1);
        // Outward is +y on the left, −y on the right.
        assert_eq!(prompt_to_model(0, [0.2, 0.0, PI])[0], 0.2);
        assert_eq!(prompt_to_model(2, [0.2, 0.0, PI])[0], -0.2);
    }

    #[test]
    fn a_bad_duration_fails_the_call() {
        assert!(command("execute_plan", &[HostArg::Float(-1.0)]).is_err());
        assert!(command("execute_plan", &[HostArg::Float(f64::NAN)]).is_err());
        assert_eq!(
            command("execute_plan", &[]),
            Ok(Command::Execute(DEFAULT_PLAN_SECONDS))
        );
    }
}
