//! The arm and hand as MuJoCo simulates them.

use mujoco_rs::prelude::{MjModel, MjtObjBase};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{JOINTS, OBJECTS};
use crate::envs::mujoco::{CameraView, Data, MujocoError, MujocoRobot, Reward, RewardProfile};
use crate::lang::compile::ArgValue;
use crate::lang::schema::Schema;
use crate::runtime::Plan;

/// The bundled arm with its five-fingered hand and scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Manipulator {
    /// The reward layer its programs' setter calls build.
    pub profile: RewardProfile,
}

impl Manipulator {
    /// With lingo's reward layer.
    pub const LINGO: Manipulator = Manipulator {
        profile: RewardProfile::Lingo,
    };
    /// With the paper's reward layer.
    pub const L2R: Manipulator = Manipulator {
        profile: RewardProfile::L2r,
    };
}

/// The movable objects (free bodies).
pub(super) const MOVABLE: [&str; 4] = ["apple", "banana", "box", "bowl"];
/// Arm joints (the first seven actuators).
pub(super) const ARM: usize = 7;
/// Full travel of each articulated joint, in [`JOINTS`] order: the drawer
/// slides 0.2 m, the faucet turns 90°.
pub(super) const TRAVEL: [f64; 2] = [0.2, std::f64::consts::FRAC_PI_2];

/// Ids the terms and metrics read.
#[derive(Clone, Debug)]
pub(super) struct Ids {
    /// A site per name in [`OBJECTS`].
    pub sites: Vec<usize>,
    /// qpos address of each articulated joint in [`JOINTS`].
    pub joints: [usize; 2],
    /// qvel address of each movable object's free joint.
    pub movable_dof: [usize; 4],
    /// Body of each movable object.
    pub movable_body: [usize; 4],
    /// Flexion joints of the fingers (qpos addresses) and their ranges.
    pub flexion: Vec<(usize, [f64; 2])>,
    /// First body of the hand (bodies from here to the hand's last are hand).
    pub hand_bodies: Vec<usize>,
}

impl Ids {
    pub fn of(model: &MjModel) -> Result<Ids, MujocoError> {
        let find = |kind, name: &str, what| {
            model
                .name_to_id(kind, name)
                .ok_or(MujocoError::UnknownName {
                    robot: "manipulator",
                    kind: what,
                    name: name.into(),
                })
        };
        let sites = OBJECTS
            .iter()
            .map(|o| find(MjtObjBase::mjOBJ_SITE, o, "site"))
            .collect::<Result<Vec<_>, _>>()?;
        let qadr = |j: usize| model.jnt_qposadr()[j] as usize;
        let mut joints = [0; 2];
        for (k, j) in JOINTS.iter().enumerate() {
            joints[k] = qadr(find(MjtObjBase::mjOBJ_JOINT, j, "joint")?);
        }
        let mut movable_dof = [0; 4];
        let mut movable_body = [0; 4];
        for (k, o) in MOVABLE.iter().enumerate() {
            let b = find(MjtObjBase::mjOBJ_BODY, o, "body")?;
            movable_body[k] = b;
            let j = model.body_jntadr()[b] as usize;
            movable_dof[k] = model.jnt_dofadr()[j] as usize;
        }
        let mut flexion = Vec::new();
        for f in ["index", "middle", "ring", "little"] {
            for part in ["mcp", "pip", "dip"] {
                let j = find(MjtObjBase::mjOBJ_JOINT, &format!("{f}_{part}"), "joint")?;
                flexion.push((qadr(j), model.jnt_range()[j]));
            }
        }
        for part in ["thumb_mcp", "thumb_ip"] {
            let j = find(MjtObjBase::mjOBJ_JOINT, part, "joint")?;
            flexion.push((qadr(j), model.jnt_range()[j]));
        }
        let hand = find(MjtObjBase::mjOBJ_BODY, "hand", "body")?;
        let hand_bodies = (hand..model.ffi().nbody as usize)
            .filter(|&b| {
                let mut p = b;
                while p != 0 && p != hand {
                    p = model.body_parentid()[p] as usize;
                }
                p == hand
            })
            .collect();
        Ok(Ids {
            sites,
            joints,
            movable_dof,
            movable_body,
            flexion,
            hand_bodies,
        })
    }

    /// The site of an object name.
    pub fn site(&self, name: &str) -> Option<usize> {
        OBJECTS
            .iter()
            .position(|o| *o == name)
            .map(|i| self.sites[i])
    }
}

/// How closed the hand is: mean flexion as a fraction of each joint's range.
pub(super) fn closure(ids: &Ids, data: &Data) -> f64 {
    let q = data.qpos();
    ids.flexion
        .iter()
        .map(|&(a, [lo, hi])| ((q[a] - lo) / (hi - lo)).clamp(0.0, 1.0))
        .sum::<f64>()
        / ids.flexion.len() as f64
}

/// Whether any hand geom touches a geom of body `body`.
pub(super) fn touching(model: &MjModel, ids: &Ids, data: &Data, body: usize) -> bool {
    let owner = |g: i32| model.geom_bodyid()[g as usize] as usize;
    data.contact().iter().any(|c| {
        let (a, b) = (owner(c.geom[0]), owner(c.geom[1]));
        (a == body && ids.hand_bodies.contains(&b)) || (b == body && ids.hand_bodies.contains(&a))
    })
}

impl MujocoRobot for Manipulator {
    fn name(&self) -> &'static str {
        "manipulator"
    }

    fn model_xml(&self) -> &'static str {
        include_str!("manipulator.xml")
    }

    fn schema(&self) -> Schema {
        super::reward_schema()
    }

    fn reset(&self, model: &MjModel, data: &mut Data, seed: u64) {
        let _ = data.reset_keyframe(0);
        // Seeds move the objects a few centimetres on the table.
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        if let Ok(ids) = Ids::of(model) {
            for &b in &ids.movable_body {
                let j = model.body_jntadr()[b] as usize;
                let a = model.jnt_qposadr()[j] as usize;
                let q = data.qpos_mut();
                q[a] += rng.random_range(-0.03..0.03);
                q[a + 1] += rng.random_range(-0.03..0.03);
            }
        }
        data.forward();
    }

    fn initial_controls(&self, model: &MjModel) -> Result<Vec<f64>, MujocoError> {
        // The first keyframe's controls (`key_ctrl` is nkey × nu).
        let nu = model.ffi().nu as usize;
        model
            .key_ctrl()
            .get(..nu)
            .filter(|_| model.ffi().nkey > 0)
            .map(<[f64]>::to_vec)
            .ok_or(MujocoError::NoKeyframe {
                robot: "manipulator",
            })
    }

    fn reward(&self, model: &MjModel, plan: &Plan) -> Result<Reward, MujocoError> {
        super::reward::build(model, plan, self.profile)
    }

    fn profile(&self) -> RewardProfile {
        self.profile
    }

    fn metric_names(&self) -> Vec<String> {
        let mut v = vec![
            "palm_x".to_string(),
            "palm_y".into(),
            "palm_z".into(),
            "hand_closure".into(),
        ];
        for o in MOVABLE {
            v.push(format!("{o}_height"));
            v.push(format!("{o}_up_z"));
            v.push(format!("{o}_touched"));
        }
        v.extend(
            [
                "apple_bowl_distance",
                "banana_bowl_distance",
                "box_bowl_distance",
                "apple_box_distance",
            ]
            .map(String::from),
        );
        v.extend(JOINTS.iter().map(|j| format!("{j}_fraction")));
        v
    }

    fn plot_panels(&self) -> Vec<(&'static str, Vec<&'static str>)> {
        vec![
            (
                "palm height (m) and hand closure",
                vec!["palm_z", "hand_closure"],
            ),
            (
                "object heights (m)",
                vec!["apple_height", "banana_height", "box_height", "bowl_height"],
            ),
            (
                "joint fractions",
                vec!["drawer_fraction", "faucet_fraction"],
            ),
        ]
    }

    fn camera(&self) -> CameraView {
        // The table top from the side opposite the arm's base, so the hand,
        // the objects, the drawer and the faucet are all in view.
        CameraView {
            track: None,
            lookat: [0.45, 0.0, 0.45],
            distance: 1.9,
            azimuth: 160.0,
            elevation: -30.0,
        }
    }

    /// An object no plan names is made weightless and, with contype 0 and
    /// conaffinity 2, touches only the arm and hand (contype 2): it rests
    /// where it is without its table contacts. Resting on the table, the
    /// banana, box and bowl are 10 of the scene's 11 contacts and 40 of its
    /// 53 constraint rows; a plan for the apple alone rolls out 1.4x
    /// faster without them, and one that names none of the four (the
    /// drawer, the faucet) about 1.8x (`mujoco.rollout`, 16 rollouts of
    /// 100 planning steps). The hand can still knock a held object, which
    /// then floats off in the rollout instead of sliding on the table:
    /// only what the reward names is planned with its true contacts.
    fn hold_unnamed_objects(&self, planning: &mut MjModel, plans: &[Plan]) {
        let named = |object: &str| {
            plans.iter().any(|p| {
                p.terms.iter().any(|call| {
                    call.args
                        .iter()
                        .any(|(_, v)| matches!(v, ArgValue::Name(n) if n == object))
                })
            })
        };
        for object in MOVABLE.into_iter().filter(|o| !named(o)) {
            let Some(body) = planning.name_to_id(MjtObjBase::mjOBJ_BODY, object) else {
                continue;
            };
            planning.body_gravcomp_mut()[body] = 1.0;
            let geoms: Vec<usize> = (0..planning.geom_bodyid().len())
                .filter(|&g| planning.geom_bodyid()[g] as usize == body)
                .collect();
            for g in geoms {
                planning.geom_contype_mut()[g] = 0;
                planning.geom_conaffinity_mut()[g] = 2;
            }
        }
    }

    fn metrics(&self, model: &MjModel, data: &Data, out: &mut Vec<f64>) {
        out.clear();
        let Ok(ids) = Ids::of(model) else { return };
        let p = |name: &str| {
            ids.site(name)
                .map_or([f64::NAN; 3], |s| data.site_xpos()[s])
        };
        let palm = p("palm");
        out.extend([palm[0], palm[1], palm[2], closure(&ids, data)]);
        for &b in &ids.movable_body {
            out.push(data.xpos()[b][2]);
            out.push(data.xmat()[b][8]);
            out.push(if touching(model, &ids, data, b) {
                1.0
            } else {
                0.0
            });
        }
        let dist = |a: &str, b: &str| {
            let (x, y) = (p(a), p(b));
            ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2) + (x[2] - y[2]).powi(2)).sqrt()
        };
        out.extend([
            dist("apple", "bowl"),
            dist("banana", "bowl"),
            dist("box", "bowl"),
            dist("apple", "box"),
        ]);
        let q = data.qpos();
        for k in 0..2 {
            out.push(q[ids.joints[k]] / TRAVEL[k]);
        }
    }
}
