//! RLingua's three host primitives for 6-D pose control: `is_close`,
//! `normalize_euler_angle` and `get_action`.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use crate::lang::schema::{function, param, FunctionKind, HostArg, Schema, ValueType};

/// Vectors closer than this (Euclidean) count as close for `is_close`:
/// metres for positions, radians for Euler-angle differences. RLingua does
/// not publish its threshold; 1 cm is a fifth of the default action limit,
/// so a controller that steps at the limit lands inside it, and 0.01 rad
/// (0.6°) is what `get_action` closes in one step once within its limit.
pub const CLOSE_DISTANCE: f64 = 0.01;

/// RLingua's default `action_limit`: the largest displacement per axis and
/// step, in metres.
pub const ACTION_LIMIT: f64 = 0.05;

/// The largest Euler-angle change per axis and step, as a multiple of the
/// action limit (0.2 rad, 11.5°, at the default limit). RLingua scales its
/// Euler limit from the action limit by a multiplier it does not publish;
/// 4 turns a gripper a quarter turn in 8 steps, the steps the position
/// limit takes to cross 40 cm, a table's reach.
pub const EULER_LIMIT_PER_ACTION_LIMIT: f64 = 4.0;

/// The controller's output, as every `rlbench-*` schema declares it.
pub const OUTPUT_DOC: &str = "[dx, dy, dz, droll, dpitch, dyaw, gripper]: pose change for this step (metres, radians) and 1.0 to open the gripper or 0.0 to close it";

/// Declare and bind RLingua's three host primitives on `schema`.
///
/// They follow RLingua's (appendix B) with one difference: `get_action`
/// returns the step the env executes, a displacement and an Euler change,
/// rather than the next absolute pose as a quaternion, because lingo's
/// RLBench-style envs take pose changes (the env knows where the gripper
/// is). [`buffer_action`] is the normalised copy the paper stores in the
/// replay buffer.
pub fn with_primitives(schema: Schema) -> Schema {
    let v3 = ValueType::Vec(3);
    let v6 = ValueType::Vec(6);
    let mut s = schema
    .function(function(
        "is_close",
        FunctionKind::Host,
        vec![param("a", v3.clone(), "a position, or Euler angles"), param("b", v3.clone(), "another")],
        ValueType::Bool,
        "Whether two 3-vectors are within 0.01 (metres for positions, radians for angles); compare a normalised, masked Euler difference with [0.0, 0.0, 0.0] to test an orientation",
    ))
    .function(function(
        "normalize_euler_angle",
        FunctionKind::Host,
        vec![
            param("e", v3.clone(), "Euler angles in radians"),
            param("symmetric_z", ValueType::Bool, "treat a half turn about z as no turn (the parallel gripper is symmetric)").default(1.0),
        ],
        v3.clone(),
        "Wrap each angle into (-π, π]; with symmetric_z, the z angle into (-π/2, π/2]",
    ))
    .function(function(
        "get_action",
        FunctionKind::Host,
        vec![
            param("current_pose", v6.clone(), "where the gripper is"),
            param("target_pose", v6, "where it should go"),
            param("gripper_open", ValueType::Bool, "the gripper command"),
            param("action_limit", ValueType::Float, "largest displacement per axis and step, metres").default(ACTION_LIMIT),
            param("symmetric_z", ValueType::Bool, "a half turn about z counts as no turn").default(1.0),
            param("euler_mask", v3, "1 to control an angle, 0 to hold it").default(1.0),
        ],
        ValueType::Vec(7),
        "The step from current to target: the displacement clipped to ±action_limit per axis, the normalised Euler difference times the mask clipped to ±4·action_limit per axis, then 1.0 to open or 0.0 to close",
    ));
    s.bind_host("is_close", Arc::new(is_close))
        .expect("declared above");
    s.bind_host("normalize_euler_angle", Arc::new(normalize_euler_angle))
        .expect("declared above");
    s.bind_host("get_action", Arc::new(get_action))
        .expect("declared above");
    s
}

/// `rlbench-pose`: the family's generic schema, one object and one target
/// pose, for controllers written before a task is chosen (RLingua's
/// code-template stage shows one).
pub fn pose_schema() -> Schema {
    let v6 = ValueType::Vec(6);
    with_primitives(
        Schema::controller("rlbench-pose", ValueType::Vec(7), OUTPUT_DOC)
            .describe("RLBench-style manipulation with 6-D pose control. Poses are [x, y, z, roll, pitch, yaw] in metres and radians, world frame.")
            .input("gripper_pose", v6.clone(), "gripper pose")
            .input("gripper_open", ValueType::Bool, "whether the gripper is open")
            .input("object_pose", v6.clone(), "pose of the object to manipulate")
            .input("target_pose", v6, "pose the task asks for"),
    )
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

fn bool_arg(args: &[HostArg<'_>], k: usize) -> Result<bool, String> {
    match args.get(k) {
        Some(HostArg::Bool(b)) => Ok(*b),
        _ => Err(format!("argument {} must be a bool", k + 1)),
    }
}

/// RLingua's angle normalisation: each angle into (-π, π]; with
/// `symmetric_z`, the z angle into (-π/2, π/2], since a parallel gripper
/// turned half a turn about its axis grips the same way.
pub fn normalize_euler(e: [f64; 3], symmetric_z: bool) -> [f64; 3] {
    let mut n = e.map(wrap_angle);
    if symmetric_z {
        n[2] = wrap_angle(2.0 * n[2]) / 2.0;
    }
    n
}

fn normalize_euler_angle(args: &[HostArg<'_>], out: &mut [f64]) -> Result<(), String> {
    let e = vec_arg(args, 0)?;
    let n = normalize_euler([e[0], e[1], e[2]], bool_arg(args, 1)?);
    out.copy_from_slice(&n);
    Ok(())
}

/// RLingua's `get_action` as the env executes it, from poses
/// `[x, y, z, roll, pitch, yaw]`: the displacement clipped per axis to
/// ±`limit`, the normalised Euler difference times `mask` clipped per axis
/// to ±`limit` × [`EULER_LIMIT_PER_ACTION_LIMIT`], and the gripper flag
/// (1 open, 0 closed).
///
/// ```
/// use lingo::envs::rlbench::step_towards;
/// let a = step_towards(&[0.0; 6], &[0.2, 0.01, 0.0, 0.0, 0.0, 3.0], true, 0.05, true, [1.0; 3]);
/// // x clipped, y within the limit; a yaw of 3 rad is 0.14 rad from a half turn
/// assert_eq!(&a[..2], &[0.05, 0.01]);
/// assert!((a[5] - (3.0 - std::f64::consts::PI)).abs() < 1e-12);
/// assert_eq!(a[6], 1.0);
/// ```
pub fn step_towards(
    current: &[f64],
    target: &[f64],
    open: bool,
    limit: f64,
    symmetric_z: bool,
    mask: [f64; 3],
) -> [f64; 7] {
    let euler_limit = limit * EULER_LIMIT_PER_ACTION_LIMIT;
    let turn = normalize_euler(
        [0, 1, 2].map(|k| target[k + 3] - current[k + 3]),
        symmetric_z,
    );
    let mut a = [0.0; 7];
    for k in 0..3 {
        a[k] = (target[k] - current[k]).clamp(-limit, limit);
        a[k + 3] = (turn[k] * mask[k]).clamp(-euler_limit, euler_limit);
    }
    a[6] = if open { 1.0 } else { 0.0 };
    a
}

/// The normalised copy of an env action that RLingua stores in the replay
/// buffer: displacement / `limit`, Euler change / the Euler limit, each in
/// [-1, 1], and the gripper flag as +1 (open) or -1 (closed).
///
/// ```
/// use lingo::envs::rlbench::buffer_action;
/// let b = buffer_action(&[0.05, -0.025, 0.0, 0.1, 0.0, 0.0, 0.0], 0.05);
/// assert_eq!(b, [1.0, -0.5, 0.0, 0.5, 0.0, 0.0, -1.0]);
/// ```
pub fn buffer_action(action: &[f64; 7], limit: f64) -> [f64; 7] {
    let euler_limit = limit * EULER_LIMIT_PER_ACTION_LIMIT;
    let mut b = [0.0; 7];
    for k in 0..3 {
        b[k] = (action[k] / limit).clamp(-1.0, 1.0);
        b[k + 3] = (action[k + 3] / euler_limit).clamp(-1.0, 1.0);
    }
    b[6] = if action[6] > 0.5 { 1.0 } else { -1.0 };
    b
}

fn get_action(args: &[HostArg<'_>], out: &mut [f64]) -> Result<(), String> {
    let (cur, tgt) = (vec_arg(args, 0)?, vec_arg(args, 1)?);
    let open = bool_arg(args, 2)?;
    let limit = match args.get(3) {
        Some(HostArg::Float(x)) => *x,
        Some(HostArg::Int(i)) => *i as f64,
        _ => return Err("action_limit must be a number".into()),
    };
    if !(limit.is_finite() && limit > 0.0) {
        return Err(format!("action_limit must be positive, got {limit}"));
    }
    let symmetric_z = bool_arg(args, 4)?;
    let m = vec_arg(args, 5)?;
    let a = step_towards(cur, tgt, open, limit, symmetric_z, [m[0], m[1], m[2]]);
    out.copy_from_slice(&a);
    Ok(())
}
