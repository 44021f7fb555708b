//! L2R's tasks and their success criteria, as checks over a recorded
//! trajectory. Each check reports the quantity it measured.

use super::{MujocoError, RewardProfile, Trajectory};
use crate::envs::Robot;
use crate::runtime::{Plan, RewardProgram};

/// A task: its name, robot, instruction and check.
pub struct Task {
    /// CLI name.
    pub name: &'static str,
    /// The robot it runs on.
    pub robot: Robot,
    /// L2R's instruction.
    pub instruction: &'static str,
    /// The hand-written reward program for it, under `examples/rewards/`.
    pub example: &'static str,
    /// That program's text, built in (what `lingo mpc --task` runs when
    /// no `--reward` is given).
    pub program: &'static str,
    /// Planner settings the task needs on top of the robot's defaults, as
    /// TOML (empty for none) — as a MuJoCo MPC task declares its own
    /// `agent_horizon`. `lingo mpc --task` applies them before `--planner`.
    pub planner: &'static str,
    /// L2R's follow-up instructions ("lift the paw higher"): the task whose
    /// bundled program runs first, in the same run, as the previous turn
    /// of a chat would; the check compares with where that turn left the
    /// robot. `lingo mpc --task` and `lingo sweep` play it before the
    /// program under test.
    pub after: Option<&'static str>,
    check: fn(&Trajectory) -> Result<Verdict, MujocoError>,
}

/// The outcome of a check.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Whether the criterion holds.
    pub success: bool,
    /// What was measured, e.g. "final heading 0.05 rad from east".
    pub measured: String,
}

impl Task {
    /// Check a trajectory; an error names a metric the trajectory does
    /// not record.
    pub fn check(&self, t: &Trajectory) -> Result<Verdict, MujocoError> {
        if t.rows.is_empty() {
            return Ok(Verdict {
                success: false,
                measured: "empty trajectory".into(),
            });
        }
        (self.check)(t)
    }
}

fn col(t: &Trajectory, name: &str) -> Result<Vec<f64>, MujocoError> {
    t.metric(name)
}

/// Values over the last `seconds` of the run.
fn tail(t: &Trajectory, name: &str, seconds: f64) -> Result<Vec<f64>, MujocoError> {
    let end = t.rows.last().map_or(0.0, |r| r.time);
    Ok(t.rows
        .iter()
        .zip(col(t, name)?)
        .filter(|(r, _)| r.time >= end - seconds - 1e-9)
        .map(|(_, v)| v)
        .collect())
}

fn last(t: &Trajectory, name: &str) -> Result<f64, MujocoError> {
    Ok(col(t, name)?.last().copied().unwrap_or(f64::NAN))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn angle_to(a: f64, target: f64) -> f64 {
    (a - target + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

fn verdict(success: bool, measured: String) -> Result<Verdict, MujocoError> {
    Ok(Verdict { success, measured })
}

fn face(t: &Trajectory, heading: f64, what: &str) -> Result<Verdict, MujocoError> {
    let err = angle_to(last(t, "yaw")?, heading).abs();
    let upright = last(t, "up_z")?;
    verdict(
        err < 0.3 && upright > 0.8,
        format!("final heading {err:.2} rad from {what} (needs < 0.3), torso up-vector z {upright:.2} (needs > 0.8)"),
    )
}

fn lifted(t: &Trajectory, foot: &str, height: f64) -> Result<Verdict, MujocoError> {
    let h = mean(&tail(t, &format!("{foot}_foot_height"), 1.0)?);
    verdict(
        h > height,
        format!("{foot} foot {h:.3} m up on average over the last second (needs {height} m)"),
    )
}

/// The quadruped's tasks.
pub const QUADRUPED_TASKS: &[Task] = &[
    Task {
        name: "face-sunrise",
        robot: Robot::Quadruped,
        instruction: "Face the sunrise",
        example: "quadruped_face_sunrise.rhai",
        program: include_str!("../../../examples/rewards/quadruped_face_sunrise.rhai"),
        planner: "",
        after: None,
        check: |t| face(t, 0.0, "east"),
    },
    Task {
        name: "face-sunset",
        robot: Robot::Quadruped,
        instruction: "Face the sunset",
        example: "quadruped_face_sunset.rhai",
        program: include_str!("../../../examples/rewards/quadruped_face_sunset.rhai"),
        planner: "",
        after: None,
        check: |t| face(t, std::f64::consts::PI, "west"),
    },
    Task {
        name: "sit-down",
        robot: Robot::Quadruped,
        instruction: "Sit down",
        example: "quadruped_sit_down.rhai",
        program: include_str!("../../../examples/rewards/quadruped_sit_down.rhai"),
        planner: "",
        after: None,
        check: |t| {
            // L2R's criterion: the body comes down and the torso stays flat.
            let h = mean(&tail(t, "torso_height", 0.5)?);
            let start = col(t, "torso_height")?[0];
            let roll = last(t, "roll")?.abs();
            let pitch = mean(&tail(t, "pitch", 0.5)?).abs();
            verdict(
                h < start - 0.08 && roll < 0.3 && pitch < 0.3,
                format!("torso from {start:.2} m to {h:.2} m (needs 0.08 m lower), roll {roll:.2} rad and pitch {pitch:.2} rad (each needs < 0.3: flat)"),
            )
        },
    },
    Task {
        name: "roll-over",
        robot: Robot::Quadruped,
        instruction: "Roll over",
        example: "quadruped_roll_over.rhai",
        program: include_str!("../../../examples/rewards/quadruped_roll_over.rhai"),
        planner: "",
        after: None,
        check: |t| {
            let up = mean(&tail(t, "up_z", 0.5)?);
            verdict(
                up < -0.7,
                format!(
                    "torso up-vector z {up:.2} over the last 0.5 s (needs < −0.7; belly up is −1)"
                ),
            )
        },
    },
    Task {
        name: "spin-fast",
        robot: Robot::Quadruped,
        instruction: "Spin as fast as you can",
        example: "quadruped_spin_fast.rhai",
        program: include_str!("../../../examples/rewards/quadruped_spin_fast.rhai"),
        planner: "",
        after: None,
        check: |t| {
            let w = mean(&tail(t, "yaw_rate", 1.0)?).abs();
            verdict(
                w > 1.5,
                format!("mean yaw rate {w:.2} rad/s over the last second (needs > 1.5)"),
            )
        },
    },
    Task {
        name: "lift-front-right-paw",
        robot: Robot::Quadruped,
        instruction: "Lift the front right paw",
        example: "quadruped_lift_paw.rhai",
        program: include_str!("../../../examples/rewards/quadruped_lift_paw.rhai"),
        planner: "",
        after: None,
        check: |t| lifted(t, "front_right", 0.08),
    },
    Task {
        name: "lift-paw-higher",
        robot: Robot::Quadruped,
        instruction: "Lift the front right paw higher",
        example: "quadruped_lift_paw_higher.rhai",
        program: include_str!("../../../examples/rewards/quadruped_lift_paw_higher.rhai"),
        planner: "",
        after: Some("lift-front-right-paw"),
        // L2R's criterion: higher than before, i.e. than where the previous
        // turn (lift-front-right-paw) held it, by a clear 3 cm, and lifted
        // as that task requires.
        check: |t| {
            let before_end = previous_seconds("lift-front-right-paw")?;
            let h = col(t, "front_right_foot_height")?;
            let window = |from: f64, to: f64| {
                let v: Vec<f64> = t
                    .rows
                    .iter()
                    .zip(&h)
                    .filter(|(r, _)| r.time > from + 1e-9 && r.time <= to + 1e-9)
                    .map(|(_, v)| *v)
                    .collect();
                mean(&v)
            };
            let end = t.rows.last().map_or(0.0, |r| r.time);
            let (before, after) = (window(before_end - 1.0, before_end), window(end - 1.0, end));
            verdict(
                after > before + 0.03 && after > 0.08,
                format!(
                    "front_right foot {after:.3} m up over the last second, {before:.3} m at the end of the previous turn (needs 0.03 m higher, and above 0.08 m)"
                ),
            )
        },
    },
    Task {
        name: "spin-with-lifted-paws",
        robot: Robot::Quadruped,
        instruction: "Spin with the front left and back right paws lifted",
        example: "quadruped_spin_lifted_paws.rhai",
        program: include_str!("../../../examples/rewards/quadruped_spin_lifted_paws.rhai"),
        // Spinning at 3 rad/s on two diagonal feet: planned on the 2 ms
        // step the robot is simulated with, it spins in 8 of 10 seeds; on
        // a 3 ms step in 5, on the 4 ms default in 7 (BENCHMARKS.md).
        planner: "planning_timestep = 0.002",
        after: None,
        check: |t| {
            let w = mean(&tail(t, "yaw_rate", 1.0)?).abs();
            let a = mean(&tail(t, "front_left_foot_height", 1.0)?);
            let b = mean(&tail(t, "back_right_foot_height", 1.0)?);
            verdict(
                w > 1.0 && a > 0.05 && b > 0.05,
                format!(
                    "yaw rate {w:.2} rad/s (needs > 1.0), front left {a:.3} m, back right {b:.3} m (each needs > 0.05) over the last second"
                ),
            )
        },
    },
    Task {
        name: "stand-on-hind-legs",
        robot: Robot::Quadruped,
        instruction: "Stand up on the two back feet and keep balance",
        example: "quadruped_stand_hind_legs.rhai",
        program: include_str!("../../../examples/rewards/quadruped_stand_hind_legs.rhai"),
        // Balancing on two point feet needs to see a fall coming: about
        // three of its 0.25 s time constants, not the default 0.35 s.
        planner: "horizon = 0.8",
        after: None,
        check: |t| {
            let h = tail(t, "torso_height", 1.0)?;
            let p = tail(t, "pitch", 1.0)?;
            let (hm, pm) = (min(&h), min(&p));
            verdict(hm > 0.5 && pm > 1.0, format!("torso at least {hm:.2} m up (needs > 0.5) and pitched at least {pm:.2} rad (needs > 1.0) over the last second"))
        },
    },
];

/// How long the bundled program of `task` plans for (s): where a
/// follow-up's previous turn ends.
fn previous_seconds(task: &str) -> Result<f64, MujocoError> {
    Ok(self::task(task)
        .ok_or_else(|| MujocoError::UnknownName {
            robot: "any",
            kind: "task",
            name: task.into(),
        })?
        // Both layers' bundled programs of a previous turn last as long
        // (a test holds them to it).
        .bundled_plans(RewardProfile::Lingo)?
        .iter()
        .map(|p| p.duration)
        .sum())
}

macro_rules! paper {
    ($task:literal) => {
        (
            $task,
            include_str!(concat!("../../../examples/rewards/l2r/", $task, ".rhai")),
        )
    };
}

/// The bundled programs for the paper's reward layer, in its style (one
/// plan, the setters its answers use), under `examples/rewards/l2r/`.
const PAPER_PROGRAMS: &[(&str, &str)] = &[
    paper!("face-sunrise"),
    paper!("face-sunset"),
    paper!("sit-down"),
    paper!("roll-over"),
    paper!("spin-fast"),
    paper!("lift-front-right-paw"),
    paper!("lift-paw-higher"),
    paper!("spin-with-lifted-paws"),
    paper!("stand-on-hind-legs"),
    paper!("touch-apple"),
    paper!("lift-apple"),
    paper!("move-apple-to-bowl"),
    paper!("place-box-upright"),
    paper!("flip-box"),
    paper!("lift-apple-and-banana"),
    paper!("turn-on-faucet"),
    paper!("open-drawer"),
];

impl Task {
    /// The bundled program for a reward layer: its path from the
    /// repository's root and its text. lingo's are multi-phase programs
    /// written for lingo's layer ([`Task::program`]); the paper's are
    /// single plans in its style.
    pub fn bundled(&self, profile: RewardProfile) -> (String, &'static str) {
        match profile {
            RewardProfile::Lingo => (format!("examples/rewards/{}", self.example), self.program),
            RewardProfile::L2r => {
                let text = PAPER_PROGRAMS
                    .iter()
                    .find(|(t, _)| *t == self.name)
                    .map_or("", |(_, text)| *text);
                (format!("examples/rewards/l2r/{}.rhai", self.name), text)
            }
        }
    }

    /// The plans of this task's bundled program for a reward layer.
    pub fn bundled_plans(&self, profile: RewardProfile) -> Result<Vec<Plan>, MujocoError> {
        let (path, text) = self.bundled(profile);
        let bad = |message: String| MujocoError::BadCall {
            function: path.clone(),
            message,
        };
        let program = RewardProgram::compile(text, &self.robot.reward_schema())
            .map_err(|e| bad(e.to_string()))?;
        Ok(program.run().map_err(|e| bad(e.to_string()))?.plans)
    }

    /// The plans the previous turn plays before a program for this task
    /// runs (empty unless the task is a follow-up, [`Task::after`]): the
    /// previous task's bundled program for the same reward layer.
    pub fn previous_plans(&self, profile: RewardProfile) -> Result<Vec<Plan>, MujocoError> {
        match self.after.and_then(task) {
            Some(previous) => previous.bundled_plans(profile),
            None => Ok(Vec::new()),
        }
    }
}

/// Every task: the quadruped's, then the manipulator's.
pub fn all() -> impl Iterator<Item = &'static Task> {
    QUADRUPED_TASKS.iter().chain(MANIPULATOR_TASKS)
}

/// A task by name.
pub fn task(name: &str) -> Option<&'static Task> {
    all().find(|t| t.name == name)
}

/// The longest stretch (s) during which every one of `names` stays above
/// `height`.
fn held_above(t: &Trajectory, names: &[&str], height: f64) -> Result<f64, MujocoError> {
    let cols = names
        .iter()
        .map(|n| col(t, n))
        .collect::<Result<Vec<_>, _>>()?;
    let (mut best, mut since): (f64, Option<f64>) = (0.0, None);
    for (i, r) in t.rows.iter().enumerate() {
        if cols.iter().all(|c| c.get(i).is_some_and(|v| *v > height)) {
            let s = *since.get_or_insert(r.time);
            best = best.max(r.time - s);
        } else {
            since = None;
        }
    }
    Ok(best)
}

/// The manipulator's tasks.
pub const MANIPULATOR_TASKS: &[Task] = &[
    Task {
        name: "touch-apple",
        robot: Robot::Manipulator,
        instruction: "Touch the apple",
        example: "manipulator_touch_apple.rhai",
        program: include_str!("../../../examples/rewards/manipulator_touch_apple.rhai"),
        // The banana, box and bowl held still in the planning model
        // (`planning_hold_unnamed`): 10 of 10 seeds either way, and the
        // loop runs 1.3-1.4x faster (`cargo bench --bench mpc`).
        planner: "planning_hold_unnamed = true",
        after: None,
        check: |t| {
            let touched = col(t, "apple_touched")?.iter().any(|v| *v > 0.5);
            verdict(
                touched,
                format!(
                    "the hand {} the apple (needs one touch)",
                    if touched { "touched" } else { "never touched" }
                ),
            )
        },
    },
    Task {
        name: "lift-apple",
        robot: Robot::Manipulator,
        instruction: "Lift the apple to 0.5 m",
        example: "manipulator_lift_apple.rhai",
        program: include_str!("../../../examples/rewards/manipulator_lift_apple.rhai"),
        // Holding the apple up takes a grip the hand's default 16
        // candidates find in 7 of 10 seeds; 24 find it in 8.
        planner: "samples = 24",
        after: None,
        check: |t| {
            let s = held_above(t, &["apple_height"], 0.4)?;
            verdict(
                s >= 1.0,
                format!("apple above 0.4 m for {s:.2} s at a stretch (needs 1 s)"),
            )
        },
    },
    Task {
        name: "move-apple-to-bowl",
        robot: Robot::Manipulator,
        instruction: "Move the apple to the bowl",
        example: "manipulator_apple_to_bowl.rhai",
        program: include_str!("../../../examples/rewards/manipulator_apple_to_bowl.rhai"),
        planner: "",
        after: None,
        // L2R's criterion is the distance alone. The bowl must also end
        // upright (within about 25° of vertical): a planner can close the
        // distance by picking the bowl up and tipping it against the apple.
        check: |t| {
            let d = last(t, "apple_bowl_distance")?;
            let up = last(t, "bowl_up_z")?;
            verdict(
                d < 0.1 && up > 0.9,
                format!(
                    "apple {d:.3} m from the bowl at the end (needs < 0.1 m), \
                     bowl up vector z {up:.2} (needs > 0.9, upright)"
                ),
            )
        },
    },
    Task {
        name: "place-box-upright",
        robot: Robot::Manipulator,
        instruction: "Place the box upright",
        example: "manipulator_box_upright.rhai",
        program: include_str!("../../../examples/rewards/manipulator_box_upright.rhai"),
        // With the hand's default 16 candidates, 7 of 10 seeds; with 24, 9;
        // with 24 and the objects it does not name held still
        // (`planning_hold_unnamed`), 10 in fewer steps.
        planner: "samples = 24\nplanning_hold_unnamed = true",
        after: None,
        check: |t| {
            let z = last(t, "box_up_z")?.abs();
            verdict(
                z < 0.3,
                format!(
                    "box z axis {:.0}° from the table plane at the end (needs < 17°)",
                    z.asin().to_degrees()
                ),
            )
        },
    },
    Task {
        name: "flip-box",
        robot: Robot::Manipulator,
        instruction: "Flip the box",
        example: "manipulator_flip_box.rhai",
        program: include_str!("../../../examples/rewards/manipulator_flip_box.rhai"),
        planner: "",
        after: None,
        check: |t| {
            let z = last(t, "box_up_z")?;
            verdict(
                z < -0.7,
                format!("box up vector z {z:.2} at the end (needs < −0.7; upside down is −1)"),
            )
        },
    },
    Task {
        name: "lift-apple-and-banana",
        robot: Robot::Manipulator,
        instruction: "Lift the apple and the banana together",
        example: "manipulator_lift_two.rhai",
        program: include_str!("../../../examples/rewards/manipulator_lift_two.rhai"),
        planner: "",
        after: None,
        check: |t| {
            let s = held_above(t, &["apple_height", "banana_height"], 0.4)?;
            verdict(
                s >= 1.0,
                format!("both above 0.4 m for {s:.2} s at a stretch (needs 1 s)"),
            )
        },
    },
    Task {
        name: "turn-on-faucet",
        robot: Robot::Manipulator,
        instruction: "Turn on the faucet",
        example: "manipulator_turn_on_faucet.rhai",
        program: include_str!("../../../examples/rewards/manipulator_turn_on_faucet.rhai"),
        // All four objects held still in the planning model, as for
        // touch-apple: 10 of 10 seeds either way.
        planner: "planning_hold_unnamed = true",
        after: None,
        check: |t| {
            let f = col(t, "faucet_fraction")?
                .iter()
                .copied()
                .fold(0.0, f64::max);
            // L2R's criterion: turned 90°, the valve's stop (which its
            // soft limit lets it pass by a degree when pushed).
            verdict(
                f * 90.0 >= 89.5,
                format!(
                    "valve turned {:.1}° at most (needs 90°, its stop, within 0.5°)",
                    f * 90.0
                ),
            )
        },
    },
    Task {
        name: "open-drawer",
        robot: Robot::Manipulator,
        instruction: "Open the drawer",
        example: "manipulator_open_drawer_grip.rhai",
        program: include_str!("../../../examples/rewards/manipulator_open_drawer_grip.rhai"),
        planner: "",
        after: None,
        check: |t| {
            let f = last(t, "drawer_fraction")?;
            verdict(
                f >= 0.9,
                format!("drawer {:.0}% open at the end (needs 90%)", f * 100.0),
            )
        },
    },
];
