//! The five tasks: their objects, goal sampling, goals and success, as
//! panda_gym v3 defines them.

use nalgebra::Vector3;
use rand::Rng;

use super::scene::{Fingers, ObjectSpec, Shape, Table};

/// One of panda_gym's tasks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Task {
    /// Bring the grasp point to a goal in the air.
    Reach,
    /// Push a cube to a goal on the table.
    Push,
    /// Pick a cube up and place it at a goal, possibly in the air.
    PickAndPlace,
    /// Slide a low-friction puck to a goal out of reach.
    Slide,
    /// Stack two cubes at their goals.
    Stack,
}

/// Every task, in panda_gym's order.
pub const TASKS: [Task; 5] = [
    Task::Reach,
    Task::Push,
    Task::Slide,
    Task::PickAndPlace,
    Task::Stack,
];

const CUBE: f64 = 0.04;
/// Height of the Slide puck (m); its radius is 0.03.
const PUCK_HEIGHT: f64 = 0.03;
const RANGE: f64 = 0.15;

impl Task {
    /// Parse an env name: `PandaPickAndPlace` (also without the prefix).
    pub fn parse(name: &str) -> Option<Task> {
        let n = name.strip_prefix("Panda").unwrap_or(name);
        let n = n.split('-').next().unwrap_or(n);
        Some(match n {
            "Reach" => Task::Reach,
            "Push" => Task::Push,
            "PickAndPlace" => Task::PickAndPlace,
            "Slide" => Task::Slide,
            "Stack" => Task::Stack,
            _ => return None,
        })
    }

    /// The env name, e.g. `PandaPush`.
    pub fn env_name(self) -> &'static str {
        match self {
            Task::Reach => "PandaReach",
            Task::Push => "PandaPush",
            Task::PickAndPlace => "PandaPickAndPlace",
            Task::Slide => "PandaSlide",
            Task::Stack => "PandaStack",
        }
    }

    /// The controller schema of the task.
    pub fn schema_name(self) -> &'static str {
        match self {
            Task::Reach => "panda-reach",
            Task::Push => "panda-push",
            Task::PickAndPlace => "panda-pick-and-place",
            Task::Slide => "panda-slide",
            Task::Stack => "panda-stack",
        }
    }

    /// Whether the fingers move (otherwise they are blocked closed).
    pub fn gripper_free(self) -> bool {
        matches!(self, Task::PickAndPlace | Task::Stack)
    }

    /// The fingers the task's scene is built with: closed at the start
    /// when they move, fixed shut when they are blocked.
    pub fn fingers(self) -> Fingers {
        if self.gripper_free() {
            Fingers::Moving(0.0)
        } else {
            Fingers::Blocked
        }
    }

    /// Steps before truncation.
    pub fn max_steps(self) -> usize {
        if self == Task::Stack {
            100
        } else {
            50
        }
    }

    /// Success distance (m).
    pub fn threshold(self) -> f64 {
        if self == Task::Stack {
            0.1
        } else {
            0.05
        }
    }

    /// Number of objects.
    pub fn num_objects(self) -> usize {
        match self {
            Task::Reach => 0,
            Task::Stack => 2,
            _ => 1,
        }
    }

    /// Goal dimension.
    pub fn goal_dim(self) -> usize {
        if self == Task::Stack {
            6
        } else {
            3
        }
    }

    /// The table.
    pub fn table(self) -> Table {
        if self == Task::Slide {
            Table {
                length: 1.4,
                centre_x: -0.1,
            }
        } else {
            Table {
                length: 1.1,
                centre_x: -0.3,
            }
        }
    }

    /// Objects at positions sampled from `rng`, and the goal.
    pub fn sample(self, rng: &mut impl Rng) -> (Vec<ObjectSpec>, Vec<f64>) {
        let xy = |rng: &mut dyn FnMut() -> f64| Vector3::new(rng(), rng(), 0.0);
        let mut u = || rng.random_range(-RANGE..RANGE);
        let cube = |p: Vector3<f64>| ObjectSpec {
            shape: Shape::Cube(CUBE),
            mass: 1.0,
            friction: 0.5,
            position: p + Vector3::new(0.0, 0.0, CUBE / 2.0),
        };
        match self {
            Task::Reach => {
                let g = Vector3::new(u(), u(), 0.0);
                let z = (u() + RANGE) / (2.0 * RANGE) * 0.3;
                (Vec::new(), vec![g.x, g.y, z])
            }
            Task::Push => {
                let goal = xy(&mut u) + Vector3::new(0.0, 0.0, CUBE / 2.0);
                let obj = xy(&mut u);
                (vec![cube(obj)], goal.as_slice().to_vec())
            }
            Task::PickAndPlace => {
                let mut goal = xy(&mut u) + Vector3::new(0.0, 0.0, CUBE / 2.0);
                let lift = (u() + RANGE) / (2.0 * RANGE) * 0.2;
                let on_table = (u() + RANGE) / (2.0 * RANGE) < 0.3;
                if !on_table {
                    goal.z += lift;
                }
                let obj = xy(&mut u);
                (vec![cube(obj)], goal.as_slice().to_vec())
            }
            Task::Slide => {
                // panda_gym's puck is 3 cm tall, and its goal sits 3 cm up
                // (where its cubes' centres would be), so a puck resting
                // on the goal is 1.5 cm from it: success needs the xy
                // distance under 4.77 cm, not 5.
                let goal = Vector3::new(0.4 + u(), u(), PUCK_HEIGHT);
                let obj = xy(&mut u);
                let puck = ObjectSpec {
                    shape: Shape::Cylinder(0.03, PUCK_HEIGHT),
                    mass: 1.0,
                    friction: 0.04,
                    position: obj + Vector3::new(0.0, 0.0, PUCK_HEIGHT / 2.0),
                };
                (vec![puck], goal.as_slice().to_vec())
            }
            Task::Stack => {
                let g = xy(&mut u);
                let a = xy(&mut u);
                // Resample the second cube until the two do not overlap.
                let mut b = xy(&mut u);
                while (b - a).norm() < 0.1 {
                    b = xy(&mut u);
                }
                let goal = vec![g.x, g.y, CUBE / 2.0, g.x, g.y, 1.5 * CUBE];
                (vec![cube(a), cube(b)], goal)
            }
        }
    }

    /// Goal distance: Euclidean norm of achieved − desired.
    pub fn distance(achieved: &[f64], desired: &[f64]) -> f64 {
        achieved
            .iter()
            .zip(desired)
            .map(|(a, d)| (a - d) * (a - d))
            .sum::<f64>()
            .sqrt()
    }
}
