//! Task furniture beyond panda_gym's loose objects: fixed fixtures, free
//! bodies made of several shapes, and bodies on a sliding joint (a
//! drawer, a button), which the RLBench-style tasks are built from.
//!
//! A part is added to a [`Scene`] after the arm and the table; its body
//! takes part in contacts like any object, and a movable part counts as
//! an object for the grasp's extra friction iterations.

use nalgebra::{Isometry3, Point3, UnitVector3, Vector3};
use rapier3d::prelude::*;

use super::Scene;

/// One shape of a part, in the part's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// A box with these half-extents (m), centred at `at`.
    Box {
        /// Half-extents along the part's x, y and z (m).
        half: [f64; 3],
        /// The box's centre and orientation in the part's frame.
        at: Isometry3<f64>,
    },
    /// A cylinder along the part's z axis (before `at`'s rotation).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half of the height (m).
        half_height: f64,
        /// The cylinder's centre and orientation in the part's frame.
        at: Isometry3<f64>,
    },
    /// A regular prism along the part's z axis: a round thing the fingers
    /// squeeze. A rapier cylinder meets a flat finger pad at one point, and
    /// squeezed at 170 N a light one (a 50 g jar lid) turns about it and
    /// shoots out of the grip; a prism's faces give a contact patch.
    Prism {
        /// Radius of the corners (m).
        radius: f64,
        /// Half of the height (m).
        half_height: f64,
        /// Number of sides.
        sides: usize,
        /// The prism's centre in the part's frame.
        at: Isometry3<f64>,
    },
}

impl Piece {
    /// A box centred at `centre` (part frame), axis-aligned with the part.
    pub fn cuboid(half: [f64; 3], centre: [f64; 3]) -> Piece {
        Piece::Box {
            half,
            at: Isometry3::translation(centre[0], centre[1], centre[2]),
        }
    }

    /// An upright cylinder (along the part's z) centred at `centre`.
    pub fn cylinder(radius: f64, half_height: f64, centre: [f64; 3]) -> Piece {
        Piece::Cylinder {
            radius,
            half_height,
            at: Isometry3::translation(centre[0], centre[1], centre[2]),
        }
    }

    /// An upright regular prism of `sides` sides centred at `centre`.
    pub fn prism(radius: f64, half_height: f64, sides: usize, centre: [f64; 3]) -> Piece {
        Piece::Prism {
            radius,
            half_height,
            sides,
            at: Isometry3::translation(centre[0], centre[1], centre[2]),
        }
    }

    fn collider(&self) -> ColliderBuilder {
        match *self {
            Piece::Box { half, at } => {
                ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, half[2] as f32)
                    .position(at.cast::<f32>())
            }
            // rapier's cylinders stand along y; a quarter turn about x
            // stands them along the part's z, as the shapes are written.
            Piece::Cylinder {
                radius,
                half_height,
                at,
            } => {
                let upright = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
                ColliderBuilder::cylinder(half_height as f32, radius as f32)
                    .position((at * upright).cast::<f32>())
            }
            Piece::Prism {
                radius,
                half_height,
                sides,
                at,
            } => {
                let corners = (0..sides).flat_map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / sides as f64;
                    let (x, y) = ((radius * a.cos()) as f32, (radius * a.sin()) as f32);
                    [-half_height, half_height].map(|z| point![x, y, z as f32])
                });
                ColliderBuilder::convex_hull(&corners.collect::<Vec<_>>())
                    .expect("a prism of three sides or more spans a solid")
                    .position(at.cast::<f32>())
            }
        }
    }
}

/// How a part's body moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mount {
    /// Does not move (a cabinet, a grill, a stand).
    Fixed,
    /// Moves freely, with this mass (kg) spread over its pieces' volume.
    Free {
        /// Mass (kg).
        mass: f64,
    },
    /// Slides along `axis` (in the part's frame at its pose) from the
    /// pose it is given, within `travel` (m). A spring of `stiffness`
    /// (N/m) pulls it towards `rest`, and `damping` (N·s/m) is the
    /// slide's friction; both through a force-based joint motor.
    Slider {
        /// Mass (kg).
        mass: f64,
        /// Direction of the slide in the part's frame.
        axis: Vector3<f64>,
        /// Lowest and highest position along the axis (m).
        travel: [f64; 2],
        /// Where it starts along the axis (m).
        start: f64,
        /// Spring stiffness towards `rest` (N/m); 0 for none.
        stiffness: f64,
        /// The spring's rest position (m).
        rest: f64,
        /// Viscous friction of the slide (N·s/m).
        damping: f64,
    },
}

/// A part: its shapes, how it moves, its pose and its friction.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// The part's frame in the world (a slider's pose at position 0).
    pub pose: Isometry3<f64>,
    /// Its shapes.
    pub pieces: Vec<Piece>,
    /// Fixed shapes a slider moves in (a button's housing, a drawer's
    /// cabinet), in the same frame; the slider never touches them. Other
    /// mounts add them as fixed shapes too.
    pub base: Vec<Piece>,
    /// How it moves.
    pub mount: Mount,
    /// Friction coefficient (combined with the other body's by product,
    /// as PyBullet does).
    pub friction: f64,
}

/// A part added to a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PartId(usize);

/// What the scene keeps of a part to read it back.
pub(super) struct PartState {
    body: RigidBodyHandle,
    /// A slider's frame at position 0 and its axis there (world).
    slide: Option<(Isometry3<f64>, UnitVector3<f64>)>,
    /// A slider's joint, until [`Scene::detach`] removes it.
    joint: Option<ImpulseJointHandle>,
}

impl Scene {
    /// Add `part` to the world.
    ///
    /// ```
    /// use lingo::envs::panda::{model::PandaModel, scene::*, scene::parts::*};
    /// use nalgebra::{Isometry3, Vector3};
    /// let m = PandaModel::bundled();
    /// let table = Table { length: 1.1, centre_x: -0.3 };
    /// let mut scene = Scene::new(&m.neutral, Fingers::Moving(0.0), table, &[]);
    /// let drawer = scene.add_part(&Part {
    ///     pose: Isometry3::translation(0.1, 0.0, 0.2),
    ///     pieces: vec![Piece::cuboid([0.01, 0.1, 0.05], [0.0; 3])],
    ///     base: vec![Piece::cuboid([0.1, 0.1, 0.1], [0.11, 0.0, 0.0])],
    ///     mount: Mount::Slider {
    ///         mass: 0.5, axis: -Vector3::x(), travel: [0.0, 0.2], start: 0.05,
    ///         stiffness: 0.0, rest: 0.0, damping: 5.0,
    ///     },
    ///     friction: 0.5,
    /// });
    /// assert!((scene.slider_position(drawer) - 0.05).abs() < 1e-4);
    /// ```
    pub fn add_part(&mut self, part: &Part) -> PartId {
        let at = |p: &Isometry3<f64>| p.cast::<f32>();
        let (builder, slide) = match part.mount {
            Mount::Fixed => (RigidBodyBuilder::fixed().position(at(&part.pose)), None),
            Mount::Free { .. } => (RigidBodyBuilder::dynamic().position(at(&part.pose)), None),
            Mount::Slider { axis, start, .. } => {
                let axis = UnitVector3::new_normalize(part.pose.rotation * axis);
                let moved = Isometry3::from_parts(
                    (part.pose.translation.vector + axis.into_inner() * start).into(),
                    part.pose.rotation,
                );
                (
                    RigidBodyBuilder::dynamic().position(at(&moved)),
                    Some((part.pose, axis)),
                )
            }
        };
        let body = self.bodies.insert(builder.ccd_enabled(false));
        let mass = match part.mount {
            Mount::Fixed => 0.0,
            Mount::Free { mass } | Mount::Slider { mass, .. } => mass,
        };
        let volume: f64 = part.pieces.iter().map(volume_of).sum();
        for piece in &part.pieces {
            let share = if volume > 0.0 {
                mass * volume_of(piece) / volume
            } else {
                0.0
            };
            let c = piece
                .collider()
                .friction(part.friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Multiply)
                .mass(share as f32);
            self.colliders.insert_with_parent(c, body, &mut self.bodies);
        }
        let joint = if let Mount::Slider {
            axis,
            travel,
            stiffness,
            rest,
            damping,
            ..
        } = part.mount
        {
            // The anchor is a fixed body at the slide's zero, carrying the
            // base: the joint's position is then the distance slid, which
            // is what the limits, the spring and the tasks' checks are
            // written in, and the joint turns off the slider's contacts
            // with the housing it slides into.
            let anchor = self.add_base(&part.pose, &part.base, part.friction);
            let axis = UnitVector::new_normalize(axis.cast::<f32>());
            let mut joint = PrismaticJointBuilder::new(axis)
                .local_anchor1(Point3::origin())
                .local_anchor2(Point3::origin())
                .limits([travel[0] as f32, travel[1] as f32])
                .contacts_enabled(false)
                .motor_model(MotorModel::ForceBased);
            // The spring and the friction are one motor: stiffness pulls
            // to `rest`, damping resists speed either way.
            joint = joint.motor_position(rest as f32, stiffness as f32, damping as f32);
            Some(
                self.impulse_joints
                    .insert(anchor, body, joint.build(), true),
            )
        } else {
            None
        };
        if !matches!(part.mount, Mount::Slider { .. }) && !part.base.is_empty() {
            self.add_base(&part.pose, &part.base, part.friction);
        }
        if part.mount != Mount::Fixed {
            self.movable_parts.push(body);
        }
        self.parts.push(PartState { body, slide, joint });
        PartId(self.parts.len() - 1)
    }

    fn add_base(
        &mut self,
        pose: &Isometry3<f64>,
        base: &[Piece],
        friction: f64,
    ) -> RigidBodyHandle {
        let body = self
            .bodies
            .insert(RigidBodyBuilder::fixed().position(pose.cast::<f32>()));
        for piece in base {
            let c = piece
                .collider()
                .friction(friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Multiply);
            self.colliders.insert_with_parent(c, body, &mut self.bodies);
        }
        body
    }

    /// A part's pose in the world.
    pub fn part_pose(&self, id: PartId) -> Isometry3<f64> {
        self.bodies[self.parts[id.0].body].position().cast()
    }

    /// A part's linear velocity (m/s).
    pub fn part_velocity(&self, id: PartId) -> Vector3<f64> {
        self.bodies[self.parts[id.0].body].linvel().cast()
    }

    /// How far a slider has slid from its zero along its axis (m); 0 for
    /// a part that is not a slider.
    pub fn slider_position(&self, id: PartId) -> f64 {
        let state = &self.parts[id.0];
        match state.slide {
            Some((zero, axis)) => {
                let p = self.part_pose(id).translation.vector - zero.translation.vector;
                p.dot(&axis)
            }
            None => 0.0,
        }
    }

    /// Free a slider from its joint: a plug pulled out of its socket, a
    /// stick out of its port, from here on a free body that collides
    /// with what it slid in. Its slider position stays measured from the
    /// slide's zero. Nothing happens to a part that is not on a joint.
    pub fn detach(&mut self, id: PartId) {
        if let Some(joint) = self.parts[id.0].joint.take() {
            self.impulse_joints.remove(joint, true);
        }
    }

    /// Whether a part is held on its slider's joint.
    pub fn is_attached(&self, id: PartId) -> bool {
        self.parts[id.0].joint.is_some()
    }

    /// The point `local` of a part (in its frame), in the world.
    pub fn part_point(&self, id: PartId, local: [f64; 3]) -> Vector3<f64> {
        (self.part_pose(id) * Point3::from(local)).coords
    }
}

fn volume_of(p: &Piece) -> f64 {
    match *p {
        Piece::Box { half, .. } => 8.0 * half[0] * half[1] * half[2],
        Piece::Cylinder {
            radius,
            half_height,
            ..
        } => std::f64::consts::PI * radius * radius * 2.0 * half_height,
        Piece::Prism {
            radius,
            half_height,
            sides,
            ..
        } => {
            let n = sides as f64;
            n / 2.0 * radius * radius * (std::f64::consts::TAU / n).sin() * 2.0 * half_height
        }
    }
}
