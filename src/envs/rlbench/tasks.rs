//! The RLBench-style tasks as data: names, groups, what a controller
//! sees, how success is judged, and episode limits. The schemas are built
//! from this table; the scenes (behind the `panda` feature) in `scenes`.

use crate::lang::schema::{Schema, ValueType};

use super::primitives::{with_primitives, OUTPUT_DOC};

/// RLingua's grouping of its RLBench tasks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Group {
    /// Reach a target.
    Reach,
    /// Pick an object and lift it.
    PickAndLift,
    /// Move an object without holding it.
    DynamicInteraction,
    /// Pick an object and put it somewhere.
    PickAndPlace,
    /// Grasps and motions that need the gripper turned.
    GripperRotation,
}

impl Group {
    /// The group's name, as RLingua writes it.
    pub fn name(self) -> &'static str {
        match self {
            Group::Reach => "reach a target",
            Group::PickAndLift => "pick and lift",
            Group::DynamicInteraction => "dynamic interaction",
            Group::PickAndPlace => "pick and place",
            Group::GripperRotation => "complex gripper rotations",
        }
    }
}

/// One of the RLBench-style tasks on lingo's rapier Panda.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Task {
    /// Press a button on a housing placed on the table.
    PushButton,
    /// Lift a saucepan's lid off by its knob.
    TakeLidOffSaucepan,
    /// Lift a folded umbrella out of its stand by the handle.
    TakeUmbrellaOutOfUmbrellaStand,
    /// Push a block across the table onto a target.
    SlideBlockToTarget,
    /// Put a jar's lid onto the jar.
    CloseJar,
    /// Take a piece of chicken off a grill and put it on the table.
    MeatOffGrill,
    /// Put a phone onto its base, turned to fit it.
    PhoneOnBase,
    /// Put an item into an open container.
    PutItemInContainer,
    /// Pull a drawer open by its handle.
    OpenDrawer,
    /// Push an open drawer shut.
    CloseDrawer,
    /// Pull a USB stick out of a computer's port.
    TakeUsbOutOfComputer,
    /// Pull a charger out of a wall socket and put it down on the table.
    UnplugCharger,
}

/// Every task, in RLingua's order of groups.
pub const TASKS: [Task; 12] = [
    Task::PushButton,
    Task::TakeLidOffSaucepan,
    Task::TakeUmbrellaOutOfUmbrellaStand,
    Task::SlideBlockToTarget,
    Task::CloseJar,
    Task::MeatOffGrill,
    Task::PhoneOnBase,
    Task::PutItemInContainer,
    Task::OpenDrawer,
    Task::CloseDrawer,
    Task::TakeUsbOutOfComputer,
    Task::UnplugCharger,
];

/// An input a task's controller reads besides the gripper's own: a pose
/// `[x, y, z, roll, pitch, yaw]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PoseInput {
    /// The input's name.
    pub name: &'static str,
    /// What the pose is of.
    pub doc: &'static str,
}

impl Task {
    /// The task's name, as RLingua and RLBench write it (`push_button`).
    pub fn name(self) -> &'static str {
        match self {
            Task::PushButton => "push_button",
            Task::TakeLidOffSaucepan => "take_lid_off_saucepan",
            Task::TakeUmbrellaOutOfUmbrellaStand => "take_umbrella_out_of_umbrella_stand",
            Task::SlideBlockToTarget => "slide_block_to_target",
            Task::CloseJar => "close_jar",
            Task::MeatOffGrill => "meat_off_grill",
            Task::PhoneOnBase => "phone_on_base",
            Task::PutItemInContainer => "put_item_in_container",
            Task::OpenDrawer => "open_drawer",
            Task::CloseDrawer => "close_drawer",
            Task::TakeUsbOutOfComputer => "take_usb_out_of_computer",
            Task::UnplugCharger => "unplug_charger",
        }
    }

    /// The task of a name; dashes may stand for underscores.
    ///
    /// ```
    /// use lingo::envs::rlbench::Task;
    /// assert_eq!(Task::parse("open-drawer"), Some(Task::OpenDrawer));
    /// assert_eq!(Task::parse("PandaPush"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Task> {
        let n = name.replace('-', "_");
        TASKS.into_iter().find(|t| t.name() == n)
    }

    /// RLingua's group of the task.
    pub fn group(self) -> Group {
        match self {
            Task::PushButton => Group::Reach,
            Task::TakeLidOffSaucepan | Task::TakeUmbrellaOutOfUmbrellaStand => Group::PickAndLift,
            Task::SlideBlockToTarget => Group::DynamicInteraction,
            Task::CloseJar | Task::MeatOffGrill | Task::PhoneOnBase | Task::PutItemInContainer => {
                Group::PickAndPlace
            }
            Task::OpenDrawer
            | Task::CloseDrawer
            | Task::TakeUsbOutOfComputer
            | Task::UnplugCharger => Group::GripperRotation,
        }
    }

    /// The controller schema's name, `rlbench-` and the task's name.
    pub fn schema_name(self) -> &'static str {
        match self {
            Task::PushButton => "rlbench-push-button",
            Task::TakeLidOffSaucepan => "rlbench-take-lid-off-saucepan",
            Task::TakeUmbrellaOutOfUmbrellaStand => "rlbench-take-umbrella-out-of-umbrella-stand",
            Task::SlideBlockToTarget => "rlbench-slide-block-to-target",
            Task::CloseJar => "rlbench-close-jar",
            Task::MeatOffGrill => "rlbench-meat-off-grill",
            Task::PhoneOnBase => "rlbench-phone-on-base",
            Task::PutItemInContainer => "rlbench-put-item-in-container",
            Task::OpenDrawer => "rlbench-open-drawer",
            Task::CloseDrawer => "rlbench-close-drawer",
            Task::TakeUsbOutOfComputer => "rlbench-take-usb-out-of-computer",
            Task::UnplugCharger => "rlbench-unplug-charger",
        }
    }

    /// What the task asks, as a task description for a prompt.
    pub fn description(self) -> &'static str {
        match self {
            Task::PushButton => "Push the button down with the gripper.",
            Task::TakeLidOffSaucepan => {
                "Take the lid off the saucepan: grasp its knob and lift it."
            }
            Task::SlideBlockToTarget => {
                "Slide the block onto the target by pushing it; it stops soon after each push."
            }
            Task::TakeUmbrellaOutOfUmbrellaStand => {
                "Take the umbrella out of its stand: grasp its handle and lift it clear."
            }
            Task::CloseJar => "Close the jar: pick its lid up from the table and put it on the jar.",
            Task::MeatOffGrill => {
                "Take the chicken off the grill and put it down on the table at the target."
            }
            Task::PhoneOnBase => {
                "Put the phone on its base, lying flat and turned to lie along it."
            }
            Task::PutItemInContainer => "Pick up the item and put it into the container.",
            Task::OpenDrawer => "Open the drawer by pulling its handle.",
            Task::CloseDrawer => "Close the open drawer by pushing it in.",
            Task::TakeUsbOutOfComputer => {
                "Take the USB stick out of the computer: grasp it and pull it straight out of its port."
            }
            Task::UnplugCharger => {
                "Unplug the charger: grasp it, pull it straight out of the wall socket, then put it down on the table."
            }
        }
    }

    /// When the task counts as solved (the sparse reward is 1 then, and
    /// the episode ends), in the spirit of RLBench's success conditions.
    pub fn success_condition(self) -> &'static str {
        match self {
            Task::PushButton => {
                "the button is pressed at least 8 mm into its housing (of 12 mm travel)"
            }
            Task::TakeLidOffSaucepan => {
                "the lid's centre is at least 10 cm above where it rested on the saucepan"
            }
            Task::SlideBlockToTarget => {
                "the block's centre is within 3 cm of the target's, on the table"
            }
            Task::TakeUmbrellaOutOfUmbrellaStand => {
                "the umbrella's foot is at least 1 cm above the stand's 16 cm rim"
            }
            Task::CloseJar => {
                "the lid rests upright on the jar, its centre within 1.2 cm of the jar's axis"
            }
            Task::MeatOffGrill => {
                "the chicken rests on the table with its centre within 4 cm of the target's"
            }
            Task::PhoneOnBase => {
                "the phone rests flat on the base, its centre within 1.5 cm of the base's and its long side within 0.15 rad of the base's"
            }
            Task::PutItemInContainer => {
                "the item is inside the container, below its 6 cm walls' top by at least 1 cm"
            }
            Task::OpenDrawer => "the drawer is pulled out at least 15 cm (of 20 cm travel)",
            Task::CloseDrawer => {
                "the drawer is pushed in to within 2 cm of closed (it starts 18 cm out)"
            }
            Task::TakeUsbOutOfComputer => {
                "the stick is out of its port (pulled 2 cm) and its centre at least 4 cm from where it started"
            }
            Task::UnplugCharger => {
                "the charger is out of its socket (pulled 2 cm) and rests on the table"
            }
        }
    }

    /// Control steps (0.04 s each) before the episode is cut off.
    pub fn max_steps(self) -> usize {
        match self {
            Task::PushButton
            | Task::TakeLidOffSaucepan
            | Task::TakeUmbrellaOutOfUmbrellaStand
            | Task::CloseDrawer
            | Task::TakeUsbOutOfComputer => 100,
            Task::SlideBlockToTarget
            | Task::OpenDrawer
            | Task::CloseJar
            | Task::MeatOffGrill
            | Task::PhoneOnBase
            | Task::PutItemInContainer
            | Task::UnplugCharger => 150,
        }
    }

    /// The poses a controller reads besides `gripper_pose` and
    /// `gripper_open`, in the order the env observes them.
    pub fn pose_inputs(self) -> &'static [PoseInput] {
        const BUTTON: PoseInput = PoseInput {
            name: "button_pose",
            doc: "the top centre of the button, with the orientation of a gripper pointing straight down at it",
        };
        const HANDLE: PoseInput = PoseInput {
            name: "handle_pose",
            doc: "the middle of the drawer's handle bar (horizontal, along the drawer's width), with the orientation of a gripper that grasps it: pointing into the drawer, fingers closing from above and below",
        };
        match self {
            Task::PushButton => &[BUTTON],
            Task::TakeLidOffSaucepan => &[
                PoseInput {
                    name: "lid_handle_pose",
                    doc: "the centre of the lid's knob (a cylinder 2.4 cm wide, 3 cm tall), with the orientation of a gripper pointing straight down at it",
                },
                PoseInput {
                    name: "saucepan_pose",
                    doc: "the centre of the saucepan's rim, upright",
                },
            ],
            Task::SlideBlockToTarget => &[
                PoseInput {
                    name: "block_pose",
                    doc: "the centre of the block (a 5 cm cube) and its orientation",
                },
                PoseInput {
                    name: "target_pose",
                    doc: "the centre of the target on the table, where the block's centre should end",
                },
            ],
            Task::TakeUmbrellaOutOfUmbrellaStand => &[
                PoseInput {
                    name: "umbrella_handle_pose",
                    doc: "the umbrella's handle, 3 cm under its top (a shaft 2.4 cm wide standing upright), with the orientation of a gripper pointing straight down at it",
                },
                PoseInput {
                    name: "stand_pose",
                    doc: "the centre of the stand's rim (a square tube 7 cm wide inside, 16 cm tall), upright",
                },
            ],
            Task::CloseJar => &[
                PoseInput {
                    name: "lid_pose",
                    doc: "the centre of the jar's lid (6.6 cm across, 2.4 cm tall), with the orientation of a gripper pointing straight down at it",
                },
                PoseInput {
                    name: "jar_pose",
                    doc: "the centre of the jar's mouth (6 cm across, 10 cm above the table), with the orientation of a gripper pointing straight down at it",
                },
            ],
            Task::MeatOffGrill => &[
                PoseInput {
                    name: "meat_pose",
                    doc: "the centre of the chicken piece (7 × 4 × 3 cm) on the grill, with the orientation of a gripper pointing down whose fingers close across its 4 cm",
                },
                PoseInput {
                    name: "target_pose",
                    doc: "the spot on the table where the chicken goes, with the orientation of a gripper pointing down",
                },
            ],
            Task::PhoneOnBase => &[
                PoseInput {
                    name: "phone_pose",
                    doc: "the centre of the phone (14 × 6.6 × 1.8 cm, lying flat), with the orientation of a gripper pointing down whose fingers close across its width",
                },
                PoseInput {
                    name: "base_pose",
                    doc: "the centre of the base's top (2 cm above the table), with the orientation the gripper must have for the phone it holds to lie along the base",
                },
            ],
            Task::PutItemInContainer => &[
                PoseInput {
                    name: "item_pose",
                    doc: "the centre of the item (a 4 cm cube), with the orientation of a gripper pointing down whose fingers close across two of its faces",
                },
                PoseInput {
                    name: "container_pose",
                    doc: "the centre of the container's floor (12 cm square inside, walls 6 cm tall), with the orientation of a gripper pointing down",
                },
            ],
            Task::OpenDrawer => &[HANDLE],
            Task::CloseDrawer => &[
                HANDLE,
                PoseInput {
                    name: "closed_handle_pose",
                    doc: "where the handle is when the drawer is closed, same orientation",
                },
            ],
            Task::TakeUsbOutOfComputer => &[
                PoseInput {
                    name: "usb_pose",
                    doc: "the point of the USB stick to grasp (it sticks out 3.5 cm from the computer's side, 1.8 cm wide, 8 mm thick, 2.5 cm above the table), with the orientation of a gripper pointing down whose fingers close across it",
                },
                PoseInput {
                    name: "pulled_out_pose",
                    doc: "where that grasp point is once the stick is pulled 6 cm straight out of its port, same orientation",
                },
            ],
            Task::UnplugCharger => &[
                PoseInput {
                    name: "charger_pose",
                    doc: "the point of the charger to grasp, 1 cm over its centre (it is 5 cm wide and 6 cm tall, plugged into a wall at 10 cm above the table), with the orientation of a gripper pointing down whose fingers close across it",
                },
                PoseInput {
                    name: "unplugged_pose",
                    doc: "where that grasp point is once the charger is pulled 6 cm straight out of the socket, same orientation",
                },
            ],
        }
    }

    /// The task's controller schema.
    ///
    /// ```
    /// use lingo::envs::rlbench::Task;
    /// let s = Task::OpenDrawer.schema();
    /// assert_eq!(s.name, "rlbench-open-drawer");
    /// assert!(s.input_decl("handle_pose").is_some());
    /// assert!(s.function_decl("get_action").is_some());
    /// ```
    pub fn schema(self) -> Schema {
        let v6 = ValueType::Vec(6);
        let mut s = Schema::controller(self.schema_name(), ValueType::Vec(7), OUTPUT_DOC)
            .describe(&format!(
                "RLBench's {} on a Franka Panda with 6-D pose control: {} Solved when {}; {} steps of 0.04 s at most. Poses are [x, y, z, roll, pitch, yaw] in metres and radians, world frame (z up, the table top at z = 0, the robot's base at x = -0.6); the gripper starts open, pointing down.",
                self.name(),
                self.description(),
                self.success_condition(),
                self.max_steps()
            ))
            .input("gripper_pose", v6.clone(), "the gripper's pose: the point between the fingertips, and its orientation (pointing down is roll π, pitch 0)")
            .input("gripper_open", ValueType::Bool, "whether the gripper is open (its fingers more than 90% apart); an open or close command completes within its step");
        for p in self.pose_inputs() {
            s = s.input(p.name, v6.clone(), p.doc);
        }
        with_primitives(s)
    }
}
