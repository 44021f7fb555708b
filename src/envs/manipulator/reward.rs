//! The manipulator's reward terms with L2R's semantics and default
//! weights: object-to-object distance 5, object height 10, orientation 5,
//! joint fraction 10; and the sim-to-real regulariser, always on in lingo's
//! reward layer and on request (`set_sim2real_regularization_reward()`) in
//! the paper's ([`RewardProfile`]): end-effector speed above 0.3 m/s,
//! joint speed above 0.7 rad/s, object speed 0.05, palm-object offset when
//! close 0.1, hand open when far from its object and closed when near 0.4.

use mujoco_rs::prelude::{MjModel, MjtObjBase};

use super::robot::{closure, Ids, ARM, TRAVEL};
use super::JOINTS;
use crate::envs::mujoco::{Data, MujocoError, Residual, Reward, RewardProfile, Terms};
use crate::runtime::{Plan, TermCall};

fn missing(call: &TermCall, param: &str) -> MujocoError {
    MujocoError::BadCall {
        function: call.function.clone(),
        message: format!("no {param}"),
    }
}

fn name(call: &TermCall, param: &str) -> Result<String, MujocoError> {
    call.name(param)
        .map(String::from)
        .ok_or_else(|| missing(call, param))
}

fn float(call: &TermCall, param: &str) -> Result<f64, MujocoError> {
    call.float(param).ok_or_else(|| missing(call, param))
}

fn site(ids: &Ids, function: &str, obj: &str) -> Result<usize, MujocoError> {
    ids.site(obj).ok_or_else(|| MujocoError::BadCall {
        function: function.into(),
        message: format!("unknown object `{obj}`"),
    })
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

/// The reward of one plan.
pub(super) fn build(
    model: &MjModel,
    plan: &Plan,
    profile: RewardProfile,
) -> Result<Reward, MujocoError> {
    // Lengths in decimetres in lingo's layer (see the quadruped's terms for
    // why), in metres in the paper's.
    let per_metre = profile.per_metre();
    let dm = move |metres: f64| per_metre * metres;
    // lingo's layer always regularises; the paper's when asked.
    let mut sim2real = profile == RewardProfile::Lingo;
    let ids = Ids::of(model)?;
    let palm = ids.site("palm").expect("palm is an object");
    let mut terms: Terms<Residual> = Terms::new();
    // A term named again moves to the end: the sum runs in the order of
    // the latest calls, as it has since these terms were first measured
    // (reordering it changes the last bits of every rollout's reward).
    let set = |terms: &mut Terms<Residual>, name: String, weight: f64, residual: Residual| {
        terms.remove(&name);
        terms.set(&name, weight, residual);
    };
    // The object the hand is working on: the other end of the last
    // distance term that involves the palm.
    let mut target: Option<usize> = None;
    for call in plan.terms.iter() {
        let f = call.function.as_str();
        match f {
            "set_l2_distance_reward" => {
                let (a, b) = (name(call, "name_obj_A")?, name(call, "name_obj_B")?);
                let (sa, sb) = (site(&ids, f, &a)?, site(&ids, f, &b)?);
                if a == "palm" {
                    target = Some(sb);
                } else if b == "palm" {
                    target = Some(sa);
                }
                set(
                    &mut terms,
                    format!("distance_{a}_{b}"),
                    5.0,
                    Box::new(move |d: &Data| {
                        dm(dist2(d.site_xpos()[sa], d.site_xpos()[sb]).sqrt()).powi(2)
                    }),
                );
            }
            "set_obj_z_position_reward" => {
                let o = name(call, "name_obj")?;
                let s = site(&ids, f, &o)?;
                let z = float(call, "z_height")?;
                set(
                    &mut terms,
                    format!("height_{o}"),
                    10.0,
                    Box::new(move |d: &Data| dm(d.site_xpos()[s][2] - z).powi(2)),
                );
            }
            "set_obj_orientation_reward" => {
                let o = name(call, "name_obj")?;
                let s = site(&ids, f, &o)?;
                let a = float(call, "x_axis_rotation_radians")?;
                // the object's z axis against the world z axis turned by a
                // about x: (0, −sin a, cos a)
                let want = [0.0, -a.sin(), a.cos()];
                set(
                    &mut terms,
                    format!("orientation_{o}"),
                    5.0,
                    Box::new(move |d: &Data| {
                        let r = d.site_xmat()[s];
                        dist2([r[2], r[5], r[8]], want)
                    }),
                );
            }
            "set_joint_fraction_reward" => {
                let j = name(call, "name_joint")?;
                let k =
                    JOINTS
                        .iter()
                        .position(|n| *n == j)
                        .ok_or_else(|| MujocoError::BadCall {
                            function: f.into(),
                            message: format!("unknown joint `{j}`"),
                        })?;
                let (adr, travel) = (ids.joints[k], TRAVEL[k]);
                let fraction = float(call, "fraction")?;
                set(
                    &mut terms,
                    format!("fraction_{j}"),
                    10.0,
                    Box::new(move |d: &Data| (d.qpos()[adr] / travel - fraction).powi(2)),
                );
            }
            "set_sim2real_regularization_reward" => sim2real = true,
            other => {
                return Err(MujocoError::BadCall {
                    function: other.into(),
                    message: "not a manipulator reward setter".into(),
                })
            }
        }
    }
    if !sim2real {
        return Ok(terms.into_reward(|r| r));
    }
    // The sim-to-real regulariser.
    let palm_id = palm;
    terms.set(
        "ee_speed",
        1.0,
        Box::new(move |d: &Data| {
            let v = d.object_velocity(MjtObjBase::mjOBJ_SITE, palm_id, false);
            let speed = (v[3] * v[3] + v[4] * v[4] + v[5] * v[5]).sqrt();
            (speed - 0.3).max(0.0).powi(2)
        }),
    );
    let nv_arm: Vec<usize> = (0..ARM).collect();
    terms.set(
        "joint_speed",
        0.1,
        Box::new(move |d: &Data| {
            nv_arm
                .iter()
                .map(|&i| (d.qvel()[i].abs() - 0.7).max(0.0).powi(2))
                .sum()
        }),
    );
    let dofs = ids.movable_dof;
    terms.set(
        "object_speed",
        0.05,
        Box::new(move |d: &Data| {
            dofs.iter()
                .map(|&a| d.qvel()[a..a + 3].iter().map(|v| v * v).sum::<f64>())
                .sum()
        }),
    );
    if let Some(obj) = target {
        terms.set(
            "grasp_offset",
            0.1,
            Box::new(move |d: &Data| {
                let r = dist2(d.site_xpos()[palm], d.site_xpos()[obj]).sqrt();
                if r < 0.1 {
                    dm(r).powi(2)
                } else {
                    0.0
                }
            }),
        );
        let ids2 = ids.clone();
        terms.set(
            "hand_open_close",
            0.4,
            Box::new(move |d: &Data| {
                let r = dist2(d.site_xpos()[palm], d.site_xpos()[obj]).sqrt();
                let want = (1.0 - (r - 0.04) / 0.08).clamp(0.0, 1.0);
                (closure(&ids2, d) - want).powi(2)
            }),
        );
    }
    Ok(terms.into_reward(|r| r))
}
