//! RLingua's RLBench-style pose interface: 6-D poses (position and Euler
//! angles), a gripper-open flag, and three host primitives.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use crate::lang::schema::{function, param, FunctionKind, HostArg, Schema, ValueType};

/// Positions closer than this count as "close" for `is_close`, in metres.
pub const CLOSE_DISTANCE: f64 = 0.01;

/// `rlbench-pose`: a controller returning a 7-D action.
pub fn pose_schema() -> Schema {
    let v3 = ValueType::Vec(3);
    let v6 = ValueType::Vec(6);
    let mut s = Schema::controller(
        "rlbench-pose",
        ValueType::Vec(7),
        "[dx, dy, dz, droll, dpitch, dyaw, gripper]: pose change for this step (metres, radians) and 1.0 to open the gripper or 0.0 to close it",
    )
    .describe("RLBench-style manipulation with 6-D pose control. Poses are [x, y, z, roll, pitch, yaw] in metres and radians, world frame.")
    .input("gripper_pose", v6.clone(), "gripper pose")
    .input("gripper_open", ValueType::Bool, "whether the gripper is open")
    .input("object_pose", v6.clone(), "pose of the object to manipulate")
    .input("target_pose", v6.clone(), "pose the task asks for")
    .function(function(
        "is_close",
        FunctionKind::Host,
        vec![param("a", v3.clone(), "a position"), param("b", v3.clone(), "another position")],
        ValueType::Bool,
        "Whether two positions are within 0.01 m",
    ))
    .function(function(
        "normalize_euler_angle",
        FunctionKind::Host,
        vec![param("e", v3.clone(), "Euler angles in radians")],
        v3.clone(),
        "Wrap each angle into (-π, π]",
    ))
    .function(function(
        "get_action",
        FunctionKind::Host,
        vec![
            param("current_pose", v6.clone(), "where the gripper is"),
            param("target_pose", v6, "where it should go"),
            param("gripper_open", ValueType::Bool, "the gripper command"),
            param("action_limit", ValueType::Float, "largest step per axis, metres and radians"),
            param("euler_mask", v3, "1 to control an angle, 0 to hold it"),
        ],
        ValueType::Vec(7),
        "The action that moves from current to target: position and masked, wrapped angle differences, scaled so no axis exceeds the limit, then the gripper flag",
    ));
    s.bind_host("is_close", Arc::new(is_close))
        .expect("declared above");
    s.bind_host("normalize_euler_angle", Arc::new(normalize_euler_angle))
        .expect("declared above");
    s.bind_host("get_action", Arc::new(get_action))
        .expect("declared above");
    s
}

fn vec_arg<'a>(args: &[HostArg<'a>], k: usize) -> Result<&'a [f64], String> {
    match args.get(k) {
        Some(HostArg::Vec(v)) => Ok(v),
        _ => Err(format!("argument {} must be a vector", k + 1)),
    }
}

/// Wrap an angle into (-π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w == -PI {
        PI
    } else {
        w
    }
}

fn is_close(args: &[HostArg<'_>], out: &mut [f64]) -> Result<(), String> {
    let (a, b) = (vec_arg(args, 0)?, vec_arg(args, 1)?);
    let d: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt();
    out[0] = f64::from(u8::from(d < CLOSE_DISTANCE));
    Ok(())
}

fn normalize_euler_angle(args: &[HostArg<'_>], out: &mut [f64]) -> Result<(), String> {
    for (o, a) in out.iter_mut().zip(vec_arg(args, 0)?) {
        *o = wrap_angle(*a);
    }
    Ok(())
}

fn get_action(args: &[HostArg<'_>], out: &mut [f64]) -> Result<(), String> {
    let (cur, tgt) = (vec_arg(args, 0)?, vec_arg(args, 1)?);
    let open = matches!(args.get(2), Some(HostArg::Bool(true)));
    let limit = match args.get(3) {
        Some(HostArg::Float(x)) => *x,
        Some(HostArg::Int(i)) => *i as f64,
        _ => return Err("action_limit must be a number".into()),
    };
    if limit.is_nan() || limit <= 0.0 {
        return Err(format!("action_limit must be positive, got {limit}"));
    }
    let mask = vec_arg(args, 4)?;
    let mut delta = [0.0; 6];
    for k in 0..3 {
        delta[k] = tgt[k] - cur[k];
        delta[k + 3] = wrap_angle(tgt[k + 3] - cur[k + 3]) * mask[k];
    }
    let largest = delta.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    let scale = if largest > limit {
        limit / largest
    } else {
        1.0
    };
    for k in 0..6 {
        out[k] = delta[k] * scale;
    }
    out[6] = if open { 1.0 } else { 0.0 };
    Ok(())
}
