//! The Panda's parameters, read from `panda.toml`.

use serde::Deserialize;

/// One arm joint and the link it moves.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joint {
    /// DH `a` (m), from the previous frame.
    pub a: f64,
    /// DH `d` (m).
    pub d: f64,
    /// DH `alpha` (rad).
    pub alpha: f64,
    /// Lower position limit (rad).
    pub lower: f64,
    /// Upper position limit (rad).
    pub upper: f64,
    /// Velocity limit (rad/s).
    pub velocity: f64,
    /// Torque limit (N m).
    pub torque: f64,
    /// Mass of the link it moves (kg).
    pub mass: f64,
    /// Radius of the link's capsule (m).
    pub radius: f64,
}

/// The hand and its two fingers.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hand {
    /// Mass (kg).
    pub mass: f64,
    /// Box half extents in the hand frame (m).
    pub half_extents: [f64; 3],
    /// Box centre beyond the flange (m).
    pub centre_z: f64,
    /// Mass of one finger (kg).
    pub finger_mass: f64,
    /// Travel of one finger (m); the width is the sum of both.
    pub finger_travel: f64,
    /// Force limit of a finger motor (N).
    pub finger_force: f64,
    /// Friction coefficient of the finger pads.
    pub finger_friction: f64,
    /// A finger's shape: the convex hull of these cross-sections, from
    /// the root to the tip.
    pub finger_profile: Vec<FingerSection>,
}

/// One horizontal cross-section of a finger: a rectangle from the pad
/// (the inner face, where the closed fingers meet) to the finger's back.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingerSection {
    /// Height beyond the flange (m).
    pub z: f64,
    /// Half the finger's width across the closing direction (m).
    pub half_width: f64,
    /// Distance from the pad to the finger's back (m).
    pub thickness: f64,
}

/// The whole robot.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PandaModel {
    /// Base position in the world (m).
    pub base: [f64; 3],
    /// Base mass (kg).
    pub base_mass: f64,
    /// Flange distance beyond frame 7 (m).
    pub flange_d: f64,
    /// Hand rotation about the flange axis (rad).
    pub hand_yaw: f64,
    /// Grasp point beyond the flange (m).
    pub grasp_offset: f64,
    /// The neutral joint angles (rad).
    pub neutral: [f64; 7],
    /// The hand.
    pub hand: Hand,
    /// The seven arm joints, base to flange.
    pub joints: Vec<Joint>,
}

impl PandaModel {
    /// The bundled model.
    ///
    /// ```
    /// let m = lingo::envs::panda::model::PandaModel::bundled();
    /// assert_eq!(m.joints.len(), 7);
    /// ```
    pub fn bundled() -> &'static PandaModel {
        static MODEL: std::sync::OnceLock<PandaModel> = std::sync::OnceLock::new();
        MODEL.get_or_init(|| {
            let m: PandaModel = toml::from_str(include_str!("panda.toml"))
                .expect("panda.toml is checked by the tests");
            assert_eq!(m.joints.len(), 7, "the Panda has seven arm joints");
            m
        })
    }

    /// Lower limits.
    pub fn lower(&self) -> [f64; 7] {
        std::array::from_fn(|i| self.joints[i].lower)
    }

    /// Upper limits.
    pub fn upper(&self) -> [f64; 7] {
        std::array::from_fn(|i| self.joints[i].upper)
    }
}
