//! The quadruped as MuJoCo simulates it.

use mujoco_rs::prelude::{MjModel, MjtObjBase};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::FEET;
use crate::envs::mujoco::{CameraView, Data, MujocoError, MujocoRobot, Reward, RewardProfile};
use crate::lang::schema::Schema;
use crate::runtime::Plan;

/// The bundled 12-DoF quadruped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Quadruped {
    /// The reward layer its programs' setter calls build.
    pub profile: RewardProfile,
}

impl Quadruped {
    /// With lingo's reward layer.
    pub const LINGO: Quadruped = Quadruped {
        profile: RewardProfile::Lingo,
    };
    /// With the paper's reward layer.
    pub const L2R: Quadruped = Quadruped {
        profile: RewardProfile::L2r,
    };
}

/// Joint angles of the standing pose, per leg (abduction, hip, knee), in
/// actuator order.
pub(super) const STAND: [f64; 12] = [
    0.0, 0.8, -1.6, 0.0, 0.8, -1.6, 0.0, 0.8, -1.6, 0.0, 0.8, -1.6,
];
/// Foot sphere radius (m): a foot touching the ground has its centre this high.
pub(super) const FOOT_RADIUS: f64 = 0.022;

/// Ids the reward terms and metrics read.
#[derive(Clone, Copy, Debug)]
pub(super) struct Ids {
    pub torso: usize,
    pub feet: [usize; 4],
}

impl Ids {
    pub fn of(model: &MjModel) -> Result<Ids, MujocoError> {
        let find = |kind, name: &str, what| {
            model
                .name_to_id(kind, name)
                .ok_or(MujocoError::UnknownName {
                    robot: "quadruped",
                    kind: what,
                    name: name.into(),
                })
        };
        let mut feet = [0; 4];
        for (k, f) in FEET.iter().enumerate() {
            feet[k] = find(MjtObjBase::mjOBJ_SITE, &format!("{f}_foot"), "site")?;
        }
        Ok(Ids {
            torso: find(MjtObjBase::mjOBJ_BODY, "torso", "body")?,
            feet,
        })
    }
}

/// The torso's orientation matrix (world from body, row-major).
pub(super) fn torso_frame(data: &Data, torso: usize) -> [f64; 9] {
    data.xmat()[torso]
}

/// Yaw (heading of the body x axis), pitch (positive looks up), roll.
pub(super) fn euler(r: &[f64; 9]) -> (f64, f64, f64) {
    let yaw = r[3].atan2(r[0]);
    let pitch = r[6].clamp(-1.0, 1.0).asin();
    let roll = r[7].atan2(r[8]);
    (yaw, pitch, roll)
}

/// World vector into the torso frame (Rᵀv).
pub(super) fn to_body(r: &[f64; 9], v: [f64; 3]) -> [f64; 3] {
    [
        r[0] * v[0] + r[3] * v[1] + r[6] * v[2],
        r[1] * v[0] + r[4] * v[1] + r[7] * v[2],
        r[2] * v[0] + r[5] * v[1] + r[8] * v[2],
    ]
}

/// Yaw rate (world z component of the torso's angular velocity; the free
/// joint's angular velocity is in the body frame).
pub(super) fn yaw_rate(data: &Data, r: &[f64; 9]) -> f64 {
    let w = &data.qvel()[3..6];
    r[6] * w[0] + r[7] * w[1] + r[8] * w[2]
}

impl MujocoRobot for Quadruped {
    fn name(&self) -> &'static str {
        "quadruped"
    }

    fn model_xml(&self) -> &'static str {
        include_str!("quadruped.xml")
    }

    fn schema(&self) -> Schema {
        super::reward_schema()
    }

    fn reset(&self, model: &MjModel, data: &mut Data, seed: u64) {
        let _ = data.reset_keyframe(0);
        // Seeds differ by heading, a small push and pose noise, so runs are
        // not copies of each other.
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let nq = model.ffi().nq as usize;
        let qpos = data.qpos_mut();
        // a random heading: facing a direction is then a task for every seed
        let yaw: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        qpos[3] = (yaw / 2.0).cos();
        qpos[6] = (yaw / 2.0).sin();
        for q in qpos.iter_mut().take(nq).skip(7) {
            *q += rng.random_range(-0.03..0.03);
        }
        let qvel = data.qvel_mut();
        qvel[0] = rng.random_range(-0.05..0.05);
        qvel[1] = rng.random_range(-0.05..0.05);
        data.ctrl_mut().copy_from_slice(&STAND);
        data.forward();
    }

    fn initial_controls(&self, _model: &MjModel) -> Result<Vec<f64>, MujocoError> {
        Ok(STAND.to_vec())
    }

    fn reward(&self, model: &MjModel, plan: &Plan) -> Result<Reward, MujocoError> {
        super::reward::build(model, plan, self.profile)
    }

    fn profile(&self) -> RewardProfile {
        self.profile
    }

    fn metric_names(&self) -> Vec<String> {
        let mut v: Vec<String> = [
            "torso_x",
            "torso_y",
            "torso_height",
            "yaw",
            "pitch",
            "roll",
            "up_z",
            "yaw_rate",
            "forward_speed",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        v.extend(FEET.iter().map(|f| format!("{f}_foot_height")));
        v
    }

    fn plot_panels(&self) -> Vec<(&'static str, Vec<&'static str>)> {
        vec![
            ("torso height (m)", vec!["torso_height"]),
            (
                "orientation (rad) and yaw rate (rad/s)",
                vec!["yaw", "pitch", "roll", "yaw_rate"],
            ),
            (
                "foot heights (m)",
                vec![
                    "front_left_foot_height",
                    "back_left_foot_height",
                    "front_right_foot_height",
                    "back_right_foot_height",
                ],
            ),
        ]
    }

    fn camera(&self) -> CameraView {
        // Follows the torso from its front left, a little above: walking,
        // turning and rearing all stay in view.
        CameraView {
            track: Some("torso"),
            lookat: [0.0; 3],
            distance: 1.8,
            azimuth: 135.0,
            elevation: -20.0,
        }
    }

    fn metrics(&self, model: &MjModel, data: &Data, out: &mut Vec<f64>) {
        out.clear();
        let Ok(ids) = Ids::of(model) else { return };
        let r = torso_frame(data, ids.torso);
        let (yaw, pitch, roll) = euler(&r);
        let p = data.xpos()[ids.torso];
        let v = data.qvel();
        let body_v = to_body(&r, [v[0], v[1], v[2]]);
        out.extend([
            p[0],
            p[1],
            p[2],
            yaw,
            pitch,
            roll,
            r[8],
            yaw_rate(data, &r),
            body_v[0],
        ]);
        out.extend(
            ids.feet
                .iter()
                .map(|&f| data.site_xpos()[f][2] - FOOT_RADIUS),
        );
    }
}
