//! Gripper primitives: `grasp` closes on an object and `ungrasp` opens, holding the arm still.
//!
//! | leaf | Success | Failure | Running |
//! | --- | --- | --- | --- |
//! | grasp | the gripper holds the object (`holding`) and the fingers have stopped | the fingers closed on nothing (pad gap below the object's size) | closing |
//! | ungrasp | the pads are open (within `margin` of the open gap) | — | opening |

use std::sync::Arc;

use super::super::read_str;
use super::ArmContext;
use crate::bt::{Input, KindSpec, Leaf, LeafContext, Names, Registry, RegistryError, Status};

struct Grasp {
    object: Input<String>,
}

impl<E: ArmContext> Leaf<E> for Grasp {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let Some(name) = read_str(&self.object, cx.bb, "grasp: `object`") else {
            return Status::Failure;
        };
        let Some(h) = cx.ctx.object_half(&name) else {
            return Status::Failure;
        };
        cx.ctx.set_motion([0.0; 3]);
        cx.ctx.set_grip(1.0);
        let settled = cx.ctx.finger_speeds().iter().all(|v| v.abs() < 0.005);
        if cx.ctx.finger_gap() < 2.0 * h[0] * 0.8 {
            return Status::Failure;
        }
        if cx.ctx.holding(&name) && settled && cx.ctx.gripper_closed_for() >= 2 {
            Status::Success
        } else {
            Status::Running
        }
    }
}

struct Ungrasp(Input<f64>);

impl<E: ArmContext> Leaf<E> for Ungrasp {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        cx.ctx.set_motion([0.0; 3]);
        cx.ctx.set_grip(-1.0);
        let Ok(margin) = self.0.get(cx.bb) else {
            return Status::Failure;
        };
        if cx.ctx.finger_gap() > cx.ctx.open_gap() - margin {
            Status::Success
        } else {
            Status::Running
        }
    }
}

pub(super) fn register<E: ArmContext>(r: &mut Registry<E>) -> Result<(), RegistryError> {
    r.register(
        KindSpec::action(
            "grasp",
            "closes the gripper on an object, holding the arm still",
        )
        .input::<String>("object", "object name")
        .naming(Names::Object),
        Arc::new(|a| {
            Ok(Box::new(Grasp {
                object: a.input("object")?,
            }))
        }),
    )?;
    r.register(
        KindSpec::action("ungrasp", "opens the gripper, holding the arm still").input_or::<f64>(
            "margin",
            0.0016,
            "the pads count as open within this of their open gap, m",
        ),
        Arc::new(|a| Ok(Box::new(Ungrasp(a.input("margin")?)))),
    )?;
    Ok(())
}
