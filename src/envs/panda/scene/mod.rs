//! The rapier world: the Panda as a multibody with position-controlled
//! joint motors, the table, and a task's objects.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use super::broad_phase::AllPairs;

pub mod parts;
use super::model::{FingerSection, PandaModel};

/// Physics step (s), as panda_gym.
pub const PHYSICS_DT: f64 = 1.0 / 500.0;
/// Physics steps per control step.
pub const SUBSTEPS: usize = 20;

/// Arm joint motor gains: stiff enough to hold the pose under gravity
/// within a millimetre, damped to be critically damped-ish at the wrist.
const ARM_STIFFNESS: f32 = 2.0e4;
const ARM_DAMPING: f32 = 4.0e2;
const FINGER_STIFFNESS: f32 = 8.0e3;
const FINGER_DAMPING: f32 = 1.0e2;
/// PyBullet's default lateral friction, which panda_gym keeps for the table
/// and the cubes. Friction is multiplied pairwise, as PyBullet does.
const DEFAULT_FRICTION: f32 = 0.5;
/// The robot's links feel no gravity: the Panda's own controller
/// compensates it, and in rapier it otherwise shows as a pose error of a
/// few millimetres that the position motors cannot remove with one solver
/// substep.
const GRAVITY_SCALE: f32 = 0.0;

/// Friction-only solver iterations while a finger touches an object.
const GRASP_FRICTION_ITERATIONS: usize = 8;

/// How near its limit (rad, or m for a finger) a joint must be for the
/// limit to be enabled for the next physics step; far more than the error
/// of reading the joint's position back from the bodies' poses.
const LIMIT_MARGIN: f64 = 1e-3;

/// The robot's colliders touch everything but each other (they are one
/// multibody, whose self-contacts are off anyway); saying so in their
/// groups lets the broad phase drop those pairs before the narrow phase.
const ROBOT: InteractionGroups =
    InteractionGroups::new(Group::GROUP_1, Group::ALL.difference(Group::GROUP_1));

/// How the fingers are simulated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fingers {
    /// Each on a position-controlled prismatic joint; they start this far
    /// apart (m).
    Moving(f64),
    /// Closed and fixed to the hand: panda_gym's `block_gripper` (Reach,
    /// Push, Slide), where the fingers are held shut throughout. Two
    /// fewer joints in the arm's multibody, whose mass matrix is most of
    /// a physics step's cost, make a step 25-35% faster.
    Blocked,
}

/// An object of a task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A cube with this edge length (m).
    Cube(f64),
    /// An upright cylinder: radius, height (m).
    Cylinder(f64, f64),
}

/// How to make one object.
#[derive(Clone, Copy, Debug)]
pub struct ObjectSpec {
    /// Shape.
    pub shape: Shape,
    /// Mass (kg).
    pub mass: f64,
    /// Friction coefficient.
    pub friction: f64,
    /// Initial centre (m).
    pub position: Vector3<f64>,
}

/// The table: length along x, centre x.
#[derive(Clone, Copy, Debug)]
pub struct Table {
    /// Length along x (m).
    pub length: f64,
    /// Centre along x (m).
    pub centre_x: f64,
}

/// The simulated world.
pub struct Scene {
    model: &'static PandaModel,
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: AllPairs,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    ccd: CCDSolver,
    gravity: Vector<f32>,
    base: RigidBodyHandle,
    links: [RigidBodyHandle; 7],
    arm_joints: [MultibodyJointHandle; 7],
    /// Link 7, which carries the hand.
    hand: RigidBodyHandle,
    /// The hand's frame on link 7.
    flange: Isometry<f32>,
    /// The finger bodies (empty when blocked: they are part of the hand).
    fingers: Vec<RigidBodyHandle>,
    finger_joints: Vec<MultibodyJointHandle>,
    /// The fingers' colliders, whatever body carries them.
    finger_colliders: Vec<ColliderHandle>,
    objects: Vec<RigidBodyHandle>,
    /// Furniture added with [`Scene::add_part`], and the bodies of those
    /// that move (which a grasp may hold, like an object).
    parts: Vec<parts::PartState>,
    movable_parts: Vec<RigidBodyHandle>,
    /// The joint frames on each side, for reading joint angles back.
    arm_frames: [(Isometry<f32>, Isometry<f32>); 7],
    finger_frames: [(Isometry<f32>, Isometry<f32>); 2],
}

fn iso32(i: &Isometry3<f64>) -> Isometry<f32> {
    i.cast::<f32>()
}

/// Rotation taking the joint's x axis (rapier's free axis) onto z (the DH
/// joint axis).
fn x_to_z() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -std::f64::consts::FRAC_PI_2)
}

impl Scene {
    /// The arm at `q`, its `fingers`, the table and `objects`.
    pub fn new(q: &[f64; 7], fingers: Fingers, table: Table, specs: &[ObjectSpec]) -> Scene {
        let finger_width = match fingers {
            Fingers::Moving(w) => w,
            Fingers::Blocked => 0.0,
        };
        let blocked = fingers == Fingers::Blocked;
        let m = PandaModel::bundled();
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut mb = MultibodyJointSet::new();
        let friction = |b: ColliderBuilder, f: f64| {
            b.friction(f as f32)
                .friction_combine_rule(CoefficientCombineRule::Multiply)
        };

        // Table and floor.
        let top = bodies.insert(RigidBodyBuilder::fixed().translation(vector![
            table.centre_x as f32,
            0.0,
            -0.2
        ]));
        colliders.insert_with_parent(
            friction(
                ColliderBuilder::cuboid(table.length as f32 / 2.0, 0.35, 0.2),
                DEFAULT_FRICTION as f64,
            ),
            top,
            &mut bodies,
        );
        let floor = bodies.insert(RigidBodyBuilder::fixed().translation(vector![0.0, 0.0, -0.45]));
        colliders.insert_with_parent(ColliderBuilder::cuboid(1.5, 1.5, 0.05), floor, &mut bodies);

        // The arm. Bodies are placed by the multibody's forward kinematics.
        let base = bodies.insert(RigidBodyBuilder::fixed().translation(vector![
            m.base[0] as f32,
            m.base[1] as f32,
            m.base[2] as f32
        ]));

        let mut links = [base; 7];
        let mut arm_joints = Vec::new();
        let mut arm_frames = [(Isometry::identity(), Isometry::identity()); 7];
        let mut parent = base;
        for (i, j) in m.joints.iter().enumerate() {
            let link = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .additional_mass(j.mass as f32)
                    .gravity_scale(GRAVITY_SCALE)
                    .angular_damping(0.0)
                    .linear_damping(0.0),
            );
            // A capsule from this frame's origin to the next joint's.
            let next = m.joints.get(i + 1);
            let to = match next {
                Some(n) => Vector3::new(n.a, -n.d * n.alpha.sin(), n.d * n.alpha.cos()),
                None => Vector3::new(0.0, 0.0, m.flange_d),
            };
            // Link 0's capsule reaches down to 1 cm above the base, so it
            // is also the pedestal: an object hitting a collider on the
            // fixed multibody root panics inside rapier 0.26
            // (generic_one_body_constraint unwraps a missing link), and the
            // capsule is symmetric about joint 1's axis anyway.
            let from = if i == 0 {
                Vector3::new(0.0, 0.0, -j.d + j.radius + 0.01)
            } else {
                Vector3::zeros()
            };
            if (to - from).norm() > 1e-6 {
                let c = ColliderBuilder::capsule_from_endpoints(
                    point![from.x as f32, from.y as f32, from.z as f32],
                    point![to.x as f32, to.y as f32, to.z as f32],
                    j.radius as f32,
                )
                .density(0.0)
                .collision_groups(ROBOT);
                colliders.insert_with_parent(c, link, &mut bodies);
            } else {
                colliders.insert_with_parent(
                    ColliderBuilder::ball(j.radius as f32)
                        .density(0.0)
                        .collision_groups(ROBOT),
                    link,
                    &mut bodies,
                );
            }
            let f1 = Isometry3::from_parts(
                Translation3::new(j.a, 0.0, 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), j.alpha) * x_to_z(),
            );
            let f2 = Isometry3::from_parts(Translation3::new(0.0, 0.0, -j.d), x_to_z());
            let (f1, f2) = (iso32(&f1), iso32(&f2));
            arm_frames[i] = (f1, f2);
            let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(f1)
                .local_frame2(f2)
                .limits(JointAxis::AngX, [j.lower as f32, j.upper as f32])
                .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                .motor_position(JointAxis::AngX, q[i] as f32, ARM_STIFFNESS, ARM_DAMPING)
                .motor_max_force(JointAxis::AngX, j.torque as f32)
                .build();
            let h = mb.insert(parent, link, joint, true).expect("a tree");
            arm_joints.push(h);
            links[i] = link;
            parent = link;
        }

        // The hand is rigid on the flange, so it is part of link 7's body
        // rather than a body of its own: every link of the multibody costs
        // a share of the mass matrix, each physics step. Link 7 keeps its
        // point mass where rapier put it (the middle of its capsule: the
        // colliders have zero density) and gains the hand's.
        let h = &m.hand;
        let hand = links[6];
        let flange = iso32(&Isometry3::from_parts(
            Translation3::new(0.0, 0.0, m.flange_d),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), m.hand_yaw),
        ));
        let link7 = MassProperties::new(
            point![0.0, 0.0, (m.flange_d / 2.0) as f32],
            m.joints[6].mass as f32,
            Vector::zeros(),
        );
        let hand_mass = box_mass(h.mass, h.half_extents).transform_by(&flange);
        bodies[hand].set_additional_mass_properties(link7 + hand_mass, false);
        colliders.insert_with_parent(
            ColliderBuilder::cuboid(
                h.half_extents[0] as f32,
                h.half_extents[1] as f32,
                h.half_extents[2] as f32,
            )
            .position(flange * Translation::new(0.0, 0.0, h.centre_z as f32))
            .density(0.0)
            .collision_groups(ROBOT),
            hand,
            &mut bodies,
        );

        // Two fingers sliding along the hand's y axis, each opening by
        // half the width, or fixed to the hand when blocked.
        let mut fingers = Vec::new();
        let mut finger_colliders = Vec::new();
        let mut finger_joints = Vec::new();
        let mut finger_frames = [(Isometry::identity(), Isometry::identity()); 2];
        for (k, side) in [1.0f64, -1.0].iter().enumerate() {
            let shape = friction(
                finger_collider(&h.finger_profile, *side, m.grasp_offset),
                h.finger_friction,
            )
            .mass(h.finger_mass as f32)
            .collision_groups(ROBOT);
            if blocked {
                let at = flange * Translation::new(0.0, 0.0, m.grasp_offset as f32);
                finger_colliders.push(colliders.insert_with_parent(
                    shape.position(at),
                    hand,
                    &mut bodies,
                ));
                continue;
            }
            // The finger's frame has its origin on the pad at the grasp
            // point's height, so the joint's frames differ only by the
            // slide; its mass is spread over its shape.
            let finger = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .gravity_scale(GRAVITY_SCALE)
                    .ccd_enabled(false),
            );
            finger_colliders.push(colliders.insert_with_parent(shape, finger, &mut bodies));
            let slide = UnitQuaternion::from_axis_angle(
                &Vector3::z_axis(),
                side * std::f64::consts::FRAC_PI_2,
            );
            let f1 = Isometry3::from_parts(Translation3::new(0.0, 0.0, m.grasp_offset), slide);
            let f2 = Isometry3::from_parts(Translation3::identity(), slide);
            let (f1, f2) = (flange * iso32(&f1), iso32(&f2));
            finger_frames[k] = (f1, f2);
            let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
                .local_frame1(f1)
                .local_frame2(f2)
                .limits(JointAxis::LinX, [0.0, h.finger_travel as f32])
                .motor_model(JointAxis::LinX, MotorModel::ForceBased)
                .motor_position(
                    JointAxis::LinX,
                    (finger_width / 2.0) as f32,
                    FINGER_STIFFNESS,
                    FINGER_DAMPING,
                )
                .motor_max_force(JointAxis::LinX, h.finger_force as f32)
                .build();
            finger_joints.push(mb.insert(hand, finger, joint, true).expect("a tree"));
            fingers.push(finger);
        }

        // Start at `q`: set the generalized coordinates, then place bodies.
        if let Some((multibody, _)) = mb.get_mut(arm_joints[0]) {
            multibody.set_self_contacts_enabled(false);
            // Generalized coordinates are laid out link by link.
            let mut disp = vec![0.0f32; multibody.ndofs()];
            let mut offset = 0;
            for link in multibody.links() {
                let h = link.rigid_body_handle();
                if let Some(i) = links.iter().position(|l| *l == h) {
                    disp[offset] = q[i] as f32;
                } else if fingers.contains(&h) {
                    disp[offset] = (finger_width / 2.0) as f32;
                }
                offset += link.joint().ndofs();
            }
            multibody.apply_displacements(&disp);
            multibody.forward_kinematics(&bodies, true);
            multibody.update_rigid_bodies(&mut bodies, true);
        }

        let mut objects = Vec::new();
        for o in specs {
            let body = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(vector![
                        o.position.x as f32,
                        o.position.y as f32,
                        o.position.z as f32
                    ])
                    .ccd_enabled(false),
            );
            let c = match o.shape {
                Shape::Cube(e) => {
                    ColliderBuilder::cuboid(e as f32 / 2.0, e as f32 / 2.0, e as f32 / 2.0)
                }
                Shape::Cylinder(r, hgt) => ColliderBuilder::cylinder(hgt as f32 / 2.0, r as f32)
                    .rotation(vector![std::f32::consts::FRAC_PI_2, 0.0, 0.0]),
            };
            colliders.insert_with_parent(
                friction(c, o.friction).mass(o.mass as f32),
                body,
                &mut bodies,
            );
            objects.push(body);
        }

        // Contacts may sink at most 0.2 mm (rapier's default is 1 mm, as
        // much as the tests' tolerance). rapier's "solver iterations" are
        // substeps, each recomputing the multibody's mass matrix — most of
        // a step's cost — so there is one, with two PGS iterations in it
        // and, while a finger touches an object, extra friction iterations
        // (see `step_physics`).
        let params = IntegrationParameters {
            dt: PHYSICS_DT as f32,
            normalized_allowed_linear_error: 0.0002,
            contact_natural_frequency: 500.0,
            num_solver_iterations: std::num::NonZeroUsize::MIN,
            num_internal_pgs_iterations: 2,
            num_additional_friction_iterations: GRASP_FRICTION_ITERATIONS,
            ..IntegrationParameters::default()
        };

        Scene {
            model: m,
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: AllPairs::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: mb,
            ccd: CCDSolver::new(),
            gravity: vector![0.0, 0.0, -9.81],
            base,
            links,
            arm_joints: arm_joints.try_into().expect("seven joints"),
            hand,
            flange,
            fingers,
            finger_joints,
            finger_colliders,
            objects,
            parts: Vec::new(),
            movable_parts: Vec::new(),
            arm_frames,
            finger_frames,
        }
    }

    /// One physics step.
    pub fn step_physics(&mut self) {
        // The extra friction iterations keep a grasped object from
        // creeping out of the fingers; nothing else needs them, and they
        // are about a sixth of a step's cost, so they run only while a
        // finger touched something movable at the end of the last step.
        self.params.num_additional_friction_iterations = if self.fingers_touch_an_object() {
            GRASP_FRICTION_ITERATIONS
        } else {
            0
        };
        self.enable_limits_where_reached();
        self.pipeline.step(
            &self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.ccd,
            None,
            &(),
            &(),
        );
    }

    /// Enable each joint's limit only while the joint is at it.
    ///
    /// rapier builds a limit constraint for every limited axis at every
    /// physics step, each with a solve against the multibody's mass
    /// matrix, although the constraint can push only once the joint is
    /// already past its limit (its impulse bounds are zero otherwise).
    /// Building it only near the limit gives the same motion, and about
    /// 5% more PickAndPlace steps per second.
    fn enable_limits_where_reached(&mut self) {
        let near = |x: f64, [lo, hi]: [f64; 2]| x < lo + LIMIT_MARGIN || x > hi - LIMIT_MARGIN;
        let q = self.joint_angles();
        for (i, h) in self.arm_joints.iter().enumerate() {
            let j = &self.model.joints[i];
            let on = near(q[i], [j.lower, j.upper]);
            set_limit(
                &mut self.multibody_joints,
                *h,
                JointAxis::AngX,
                on.then_some([j.lower, j.upper]),
            );
        }
        for k in 0..self.finger_joints.len() {
            let travel = [0.0, self.model.hand.finger_travel];
            let on = near(self.finger_opening(k), travel);
            let h = self.finger_joints[k];
            set_limit(
                &mut self.multibody_joints,
                h,
                JointAxis::LinX,
                on.then_some(travel),
            );
        }
    }

    fn fingers_touch_an_object(&self) -> bool {
        self.finger_colliders.iter().any(|&f| {
            self.narrow_phase.contact_pairs_with(f).any(|pair| {
                let other = if pair.collider1 == f {
                    pair.collider2
                } else {
                    pair.collider1
                };
                pair.has_any_active_contact
                    && self.colliders[other].parent().is_some_and(|b| {
                        self.objects.contains(&b) || self.movable_parts.contains(&b)
                    })
            })
        })
    }

    /// Set the arm joints' position targets (clamped to the limits).
    pub fn set_arm_targets(&mut self, q: &[f64; 7]) {
        for (i, h) in self.arm_joints.iter().enumerate() {
            let j = &self.model.joints[i];
            if let Some((multibody, link)) = self.multibody_joints.get_mut(*h) {
                if let Some(l) = multibody.link_mut(link) {
                    l.joint.data.set_motor_position(
                        JointAxis::AngX,
                        q[i].clamp(j.lower, j.upper) as f32,
                        ARM_STIFFNESS,
                        ARM_DAMPING,
                    );
                }
            }
        }
    }

    /// Set the finger width target (m, clamped to the travel; no effect
    /// when the fingers are blocked).
    pub fn set_finger_target(&mut self, width: f64) {
        let half = (width / 2.0).clamp(0.0, self.model.hand.finger_travel) as f32;
        for h in &self.finger_joints {
            if let Some((multibody, link)) = self.multibody_joints.get_mut(*h) {
                if let Some(l) = multibody.link_mut(link) {
                    l.joint.data.set_motor_position(
                        JointAxis::LinX,
                        half,
                        FINGER_STIFFNESS,
                        FINGER_DAMPING,
                    );
                }
            }
        }
    }

    fn body(&self, h: RigidBodyHandle) -> &RigidBody {
        &self.bodies[h]
    }

    /// The arm's joint angles, read back from the bodies' poses.
    pub fn joint_angles(&self) -> [f64; 7] {
        std::array::from_fn(|i| {
            let parent = if i == 0 { self.base } else { self.links[i - 1] };
            let (f1, f2) = &self.arm_frames[i];
            let a = self.body(parent).position() * f1;
            let b = self.body(self.links[i]).position() * f2;
            let rel = (a.inverse() * b).rotation.to_rotation_matrix();
            let r = rel.matrix();
            (r[(2, 1)] as f64).atan2(r[(1, 1)] as f64)
        })
    }

    /// The distance between the fingers (m; 0 when they are blocked).
    pub fn finger_width(&self) -> f64 {
        (0..self.fingers.len())
            .map(|k| self.finger_opening(k))
            .sum()
    }

    /// How far finger `k` has slid out from the middle (m).
    fn finger_opening(&self, k: usize) -> f64 {
        let (f1, f2) = &self.finger_frames[k];
        let a = self.body(self.hand).position() * f1;
        let b = self.body(self.fingers[k]).position() * f2;
        (a.inverse() * b).translation.vector.x as f64
    }

    /// The grasp point's world position and velocity.
    pub fn grasp_point(&self) -> (Vector3<f64>, Vector3<f64>) {
        let hand = self.body(self.hand);
        let p = hand.position() * self.flange * point![0.0, 0.0, self.model.grasp_offset as f32];
        let v = hand.velocity_at_point(&p);
        (p.coords.cast(), v.cast())
    }

    /// An object's position, orientation (quaternion), linear and angular
    /// velocity.
    pub fn object(
        &self,
        i: usize,
    ) -> (
        Vector3<f64>,
        UnitQuaternion<f64>,
        Vector3<f64>,
        Vector3<f64>,
    ) {
        let b = self.body(self.objects[i]);
        (
            b.translation().cast(),
            b.rotation().cast(),
            b.linvel().cast(),
            b.angvel().cast(),
        )
    }

    /// Number of objects.
    pub fn num_objects(&self) -> usize {
        self.objects.len()
    }

    /// Whether every body is finite, within 10 m of the origin and slower
    /// than 100 m/s — false once the physics has blown up, before rapier's
    /// own assertions on far-away bodies would fire.
    pub fn is_sane(&self) -> bool {
        self.bodies.iter().all(|(_, b)| {
            let p = b.translation();
            let v = b.linvel();
            p.iter().all(|x| x.is_finite() && x.abs() < 10.0)
                && v.iter().all(|x| x.is_finite() && x.abs() < 100.0)
        })
    }

    /// Push an object: add to its linear velocity (tests).
    pub fn push_object(&mut self, i: usize, dv: Vector3<f64>) {
        let b = &mut self.bodies[self.objects[i]];
        let v = *b.linvel() + dv.cast::<f32>();
        b.set_linvel(v, true);
    }
}

/// Enable (`Some`) or disable a joint's limit on one axis.
fn set_limit(
    joints: &mut MultibodyJointSet,
    h: MultibodyJointHandle,
    axis: JointAxis,
    limits: Option<[f64; 2]>,
) {
    if let Some(l) = joints.get_mut(h).and_then(|(mb, link)| mb.link_mut(link)) {
        match limits {
            Some([lo, hi]) => {
                l.joint.data.set_limits(axis, [lo as f32, hi as f32]);
            }
            None => l.joint.data.limit_axes.remove(axis.into()),
        }
    }
}

/// A finger's collider in its own frame (origin on the pad at the grasp
/// point's height): the convex hull of the profile's sections, its back
/// toward `side` along y.
fn finger_collider(profile: &[FingerSection], side: f64, grasp_offset: f64) -> ColliderBuilder {
    let points: Vec<Point<f32>> = profile
        .iter()
        .flat_map(|s| {
            let z = (s.z - grasp_offset) as f32;
            let (w, t) = (s.half_width as f32, (side * s.thickness) as f32);
            [
                point![-w, 0.0, z],
                point![w, 0.0, z],
                point![-w, t, z],
                point![w, t, z],
            ]
        })
        .collect();
    ColliderBuilder::convex_hull(&points).expect("the finger profile spans a solid")
}

/// A body's mass with the inertia of a solid box of these half-extents,
/// centred on the body's origin.
///
/// `additional_mass` alone would leave the inertia at zero (the colliders
/// have zero density), and a point-mass hand on joint 7 makes the wrist
/// blow up when the hand is pressed into an object.
fn box_mass(mass: f64, half: [f64; 3]) -> MassProperties {
    let [a, b, c] = half.map(|x| x * x);
    let inertia = vector![b + c, a + c, a + b] * (mass / 3.0);
    MassProperties::new(Point::origin(), mass as f32, inertia.cast::<f32>())
}
