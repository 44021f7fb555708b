//! The quadruped's reward terms with L2R's semantics: defaults, then each
//! setter call of a plan sets targets (and so enables terms) or, with
//! `()`, disables them. Default weights follow L2R's table: CoM xy 0.3,
//! height 1.0, yaw 0.3, pitch 0.6, roll 0.1, forward and sideways velocity
//! 0.1, yaw speed 0.1, foot x/y 1, foot z 2; plus, in lingo's reward layer
//! ([`RewardProfile`]), small balance, effort and posture regularisers.

use mujoco_rs::prelude::MjModel;

use super::robot::{euler, to_body, torso_frame, yaw_rate, Ids, FOOT_RADIUS, STAND};
use super::FEET;
use crate::envs::mujoco::{Data, MujocoError, Residual, Reward, RewardProfile, Terms};
use crate::runtime::{Plan, TermCall};

/// Nominal foot positions in the torso frame (x, y): under the hips.
const NOMINAL: [[f64; 2]; 4] = [[0.2, 0.15], [-0.2, 0.15], [0.2, -0.15], [-0.2, -0.15]];

/// A foot's periodic stepping, as `set_feet_stepping_parameters` sets it.
#[derive(Clone, Copy, Debug)]
struct Stepping {
    frequency: f64,
    air_ratio: f64,
    phase: f64,
    up_down: f64,
    forward_back: f64,
}

impl Stepping {
    fn angle(&self, t: f64) -> f64 {
        std::f64::consts::TAU * (self.frequency * t + self.phase)
    }

    /// Foot height target: max(a sin(2π(bt + c)) + k, 0) / (1 + k), with
    /// k = sin(π(air_ratio − ½)) so the foot is up for `air_ratio` of the
    /// cycle (k = 0, the plain max(a sin, 0), at an air ratio of one half).
    fn height(&self, t: f64) -> f64 {
        let k = (std::f64::consts::PI * (self.air_ratio - 0.5)).sin();
        self.up_down * ((self.angle(t).sin() + k).max(0.0) / (1.0 + k).max(1e-6))
    }

    fn forward(&self, t: f64) -> f64 {
        self.forward_back * self.angle(t).cos()
    }
}

/// What a term measures.
#[derive(Clone, Copy, Debug)]
enum Quantity {
    Height(f64),
    Pitch(f64),
    Roll(f64),
    Location([f64; 2]),
    VelocityX(f64),
    VelocityY(f64),
    Heading(f64),
    TurningSpeed(f64),
    FootZ(usize, f64),
    FootX(usize, f64),
    FootY(usize, f64),
    StepZ(usize, Stepping),
    StepX(usize, Stepping),
    Balance,
    Posture,
    Effort,
}

/// L2R's default terms, in force until a setter call changes them.
fn defaults() -> Terms<Quantity> {
    let mut t = Terms::new();
    t.set("torso_height", 1.0, Quantity::Height(0.3));
    t.set("torso_pitch", 0.6, Quantity::Pitch(0.0));
    t.set("torso_roll", 0.1, Quantity::Roll(0.0));
    t.set("torso_velocity_x", 0.1, Quantity::VelocityX(0.0));
    t.set("torso_velocity_y", 0.1, Quantity::VelocityY(0.0));
    t.set("turning_speed", 0.1, Quantity::TurningSpeed(0.0));
    t.set("balance", 0.3, Quantity::Balance);
    t.set("posture", 0.02, Quantity::Posture);
    t.set("effort", 1e-5, Quantity::Effort);
    t
}

fn float(call: &TermCall, name: &str) -> Option<f64> {
    call.float(name)
}

fn vec2(call: &TermCall, name: &str) -> Option<[f64; 2]> {
    call.vector(name)
        .filter(|v| v.len() == 2)
        .map(|v| [v[0], v[1]])
}

fn foot(call: &TermCall) -> Result<usize, MujocoError> {
    call.name("foot_name")
        .and_then(|n| FEET.iter().position(|f| *f == n))
        .ok_or_else(|| MujocoError::BadCall {
            function: call.function.clone(),
            message: "no valid foot_name".into(),
        })
}

fn apply(terms: &mut Terms<Quantity>, call: &TermCall) -> Result<(), MujocoError> {
    match call.function.as_str() {
        "set_torso_targets" => {
            let mut one = |name: &str, weight: f64, q: Option<Quantity>| match q {
                Some(q) => terms.set(name, weight, q),
                None => terms.remove(name),
            };
            one(
                "torso_height",
                1.0,
                float(call, "target_torso_height").map(Quantity::Height),
            );
            one(
                "torso_pitch",
                0.6,
                float(call, "target_torso_pitch").map(Quantity::Pitch),
            );
            one(
                "torso_roll",
                0.1,
                float(call, "target_torso_roll").map(Quantity::Roll),
            );
            one(
                "torso_location",
                0.3,
                vec2(call, "target_torso_location_xy").map(Quantity::Location),
            );
            let v = vec2(call, "target_torso_velocity_xy");
            one(
                "torso_velocity_x",
                0.1,
                v.map(|v| Quantity::VelocityX(v[0])),
            );
            one(
                "torso_velocity_y",
                0.1,
                v.map(|v| Quantity::VelocityY(v[1])),
            );
            one(
                "torso_heading",
                0.3,
                float(call, "target_torso_heading").map(Quantity::Heading),
            );
            one(
                "turning_speed",
                0.1,
                float(call, "target_turning_speed").map(Quantity::TurningSpeed),
            );
        }
        "set_feet_pos_parameters" => {
            let k = foot(call)?;
            let f = FEET[k];
            let mut one = |name: String, weight: f64, q: Option<Quantity>| match q {
                Some(q) => terms.set(&name, weight, q),
                None => terms.remove(&name),
            };
            one(
                format!("{f}_lift"),
                2.0,
                float(call, "lift_height").map(|h| Quantity::FootZ(k, h)),
            );
            one(
                format!("{f}_extend"),
                1.0,
                float(call, "extend_forward").map(|x| Quantity::FootX(k, x)),
            );
            one(
                format!("{f}_inward"),
                1.0,
                float(call, "move_inward").map(|y| Quantity::FootY(k, y)),
            );
        }
        "set_feet_stepping_parameters" => {
            let k = foot(call)?;
            let f = FEET[k];
            let on = call.flag("should_activate") == Some(true);
            if on {
                let s = Stepping {
                    frequency: float(call, "stepping_frequency").unwrap_or(0.0),
                    air_ratio: float(call, "air_ratio").unwrap_or(0.5),
                    phase: float(call, "phase_offset").unwrap_or(0.0),
                    up_down: float(call, "swing_up_down").unwrap_or(0.0),
                    forward_back: float(call, "swing_forward_back").unwrap_or(0.0),
                };
                terms.set(&format!("{f}_stepping_z"), 2.0, Quantity::StepZ(k, s));
                terms.set(&format!("{f}_stepping_x"), 1.0, Quantity::StepX(k, s));
            } else {
                terms.remove(&format!("{f}_stepping_z"));
                terms.remove(&format!("{f}_stepping_x"));
            }
        }
        other => {
            return Err(MujocoError::BadCall {
                function: other.into(),
                message: "not a quadruped reward setter".into(),
            })
        }
    }
    Ok(())
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

fn sq(x: f64) -> f64 {
    x * x
}

/// The closure computing one quantity's squared residual. In lingo's
/// layer lengths enter in decimetres (`per_metre` 10), so that a 10 cm
/// error weighs as much as a 1 rad or 1 m/s error and L2R's default
/// weights (which it chose to give terms similar magnitudes) keep that
/// balance; in the paper's, in metres.
fn residual(ids: Ids, q: Quantity, per_metre: f64) -> Residual {
    let dm = move |metres: f64| per_metre * metres;
    let t = ids.torso;
    let foot_body = move |d: &Data, k: usize| {
        let r = torso_frame(d, t);
        let p = d.xpos()[t];
        let f = d.site_xpos()[ids.feet[k]];
        to_body(&r, [f[0] - p[0], f[1] - p[1], f[2] - p[2]])
    };
    match q {
        Quantity::Height(h) => Box::new(move |d| sq(dm(d.xpos()[t][2] - h))),
        Quantity::Pitch(a) => Box::new(move |d| sq(wrap(euler(&torso_frame(d, t)).1 - a))),
        Quantity::Roll(a) => Box::new(move |d| {
            // The Euler roll atan2(r₇, r₈) turns to noise as the torso
            // stands up (gimbal lock), so its error counts by cos²(pitch)
            // = r₇² + r₈²: in full when level, fading out when upright.
            let r = torso_frame(d, t);
            (r[7] * r[7] + r[8] * r[8]) * sq(wrap(euler(&r).2 - a))
        }),
        Quantity::Location(xy) => Box::new(move |d| {
            let p = d.xpos()[t];
            sq(dm(p[0] - xy[0])) + sq(dm(p[1] - xy[1]))
        }),
        Quantity::VelocityX(v) => Box::new(move |d| {
            let q = d.qvel();
            sq(to_body(&torso_frame(d, t), [q[0], q[1], q[2]])[0] - v)
        }),
        Quantity::VelocityY(v) => Box::new(move |d| {
            let q = d.qvel();
            sq(to_body(&torso_frame(d, t), [q[0], q[1], q[2]])[1] - v)
        }),
        Quantity::Heading(a) => Box::new(move |d| sq(wrap(euler(&torso_frame(d, t)).0 - a))),
        Quantity::TurningSpeed(w) => Box::new(move |d| sq(yaw_rate(d, &torso_frame(d, t)) - w)),
        Quantity::FootZ(k, h) => {
            Box::new(move |d| sq(dm(d.site_xpos()[ids.feet[k]][2] - FOOT_RADIUS - h)))
        }
        Quantity::FootX(k, x) => {
            Box::new(move |d| sq(dm(foot_body(d, k)[0] - (NOMINAL[k][0] + x))))
        }
        Quantity::FootY(k, y) => {
            // inward: towards the body's centre line
            let side = NOMINAL[k][1].signum();
            Box::new(move |d| sq(dm(foot_body(d, k)[1] - side * (NOMINAL[k][1].abs() - y))))
        }
        Quantity::StepZ(k, s) => Box::new(move |d| {
            sq(dm(d.site_xpos()[ids.feet[k]][2]
                - FOOT_RADIUS
                - s.height(d.time())))
        }),
        Quantity::StepX(k, s) => Box::new(move |d| {
            sq(dm(
                foot_body(d, k)[0] - (NOMINAL[k][0] + s.forward(d.time()))
            ))
        }),
        Quantity::Balance => Box::new(move |d| {
            // the torso over the middle of the feet it stands on: each foot
            // counts by how close it is to the ground, so a lifted paw
            // leaves the support
            let p = d.xpos()[t];
            let (mut cx, mut cy, mut w) = (0.0, 0.0, 1e-9);
            for &f in &ids.feet {
                let s = d.site_xpos()[f];
                let k = (-(s[2] - FOOT_RADIUS).max(0.0) / 0.02).exp();
                cx += k * s[0];
                cy += k * s[1];
                w += k;
            }
            // Only while the torso is belly down or nose up: lying on its
            // side or back, the feet stick out and this term would be a
            // barrier against rolling over.
            let r = torso_frame(d, t);
            let belly_down = (1.0 - r[7] * r[7]) * (r[8] + 1.0).clamp(0.0, 1.0);
            belly_down * (sq(dm(p[0] - cx / w)) + sq(dm(p[1] - cy / w)))
        }),
        Quantity::Posture => Box::new(move |d| {
            d.qpos()[7..19]
                .iter()
                .zip(STAND.iter())
                .map(|(q, s)| sq(q - s))
                .sum()
        }),
        Quantity::Effort => Box::new(move |d| d.actuator_force().iter().map(|f| f * f).sum()),
    }
}

/// The reward of one plan.
pub(super) fn build(
    model: &MjModel,
    plan: &Plan,
    profile: RewardProfile,
) -> Result<Reward, MujocoError> {
    let ids = Ids::of(model)?;
    let mut terms = defaults();
    if profile == RewardProfile::L2r {
        // The paper's reward has none of lingo's regularisers.
        for extra in ["balance", "posture", "effort"] {
            terms.remove(extra);
        }
    }
    for call in plan.terms.iter() {
        apply(&mut terms, call)?;
    }
    let per_metre = profile.per_metre();
    Ok(terms.into_reward(|q| residual(ids, q, per_metre)))
}
