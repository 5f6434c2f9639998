//! Conditions on an arm scene, each read from the observed view (`task::ArmView`): what the
//! robot's encoders, its gripper and its camera (through the scene's faults and estimate) say.
//! A scene's goal names the same tests, which the referee asks of the truth.
//!
//! | leaf | Success | Failure |
//! | --- | --- | --- |
//! | holding | the gripper holds the object (`ArmView::holding`: the pads on its faces under a closing command, kept until they leave it) | otherwise |
//! | gripper_closed_for | the gripper has been commanded closed for `ticks` control periods | otherwise |
//! | on_top | `object` rests on `on` (centred, at the stacked height, no more than 1 mm over it plus the camera's noise) | otherwise |
//! | in_region | `object`'s centre is inside the scene's region `region` | otherwise |
//! | lifted | `object`'s centre is `height` above where it rests on the table | otherwise |
//! | upright | `object`'s z axis is within `tolerance_rad` of the vertical | otherwise |
//! | over | the grip point (or the `carrying` object's centre) is within `tolerance` of the object's vertical axis, above its centre | otherwise |
//! | descended | the grip point is within `tolerance` of where `descend` onto `onto` (carrying `carrying`) ends | otherwise |
//!
//! `over` and `descended` let a tree choose a primitive from the state alone (a reactive expert,
//! the kind DAgger's labels need), where a sequence chooses from how far it has got.

use std::sync::Arc;

use super::super::read_str;
use super::ArmContext;
use super::motion::{DescendPorts, descend_target};
use crate::bt::{Input, KindSpec, Leaf, LeafContext, Names, Registry, RegistryError, Status};
use crate::task::ArmView;

struct Holding(Input<String>);

impl<E: ArmContext> Leaf<E> for Holding {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        Status::from_bool(
            read_str(&self.0, cx.bb, "holding: `object`").is_some_and(|n| cx.ctx.holding(&n)),
        )
    }
}

struct ClosedFor(Input<i64>);

impl<E: ArmContext> Leaf<E> for ClosedFor {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        Status::from_bool(
            self.0
                .get(cx.bb)
                .is_ok_and(|n| cx.ctx.gripper_closed_for() as i64 >= n),
        )
    }
}

struct OnTop(Input<String>, Input<String>);

impl<E: ArmContext> Leaf<E> for OnTop {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        match (
            read_str(&self.0, cx.bb, "on_top: `object`"),
            read_str(&self.1, cx.bb, "on_top: `on`"),
        ) {
            (Some(a), Some(b)) => Status::from_bool(cx.ctx.on_top(&a, &b)),
            _ => Status::Failure,
        }
    }
}

struct Touching(Input<String>, Input<String>);

impl<E: ArmContext> Leaf<E> for Touching {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        match (
            read_str(&self.0, cx.bb, "touching: `object`"),
            read_str(&self.1, cx.bb, "touching: `with`"),
        ) {
            (Some(a), Some(b)) => Status::from_bool(cx.ctx.touching(&a, &b)),
            _ => Status::Failure,
        }
    }
}

struct InRegion(Input<String>, Input<String>);

impl<E: ArmContext> Leaf<E> for InRegion {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        match (
            read_str(&self.0, cx.bb, "in_region: `object`"),
            read_str(&self.1, cx.bb, "in_region: `region`"),
        ) {
            (Some(o), Some(r)) => Status::from_bool(cx.ctx.in_region(&o, &r)),
            _ => Status::Failure,
        }
    }
}

struct Lifted(Input<String>, Input<f64>);

impl<E: ArmContext> Leaf<E> for Lifted {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        match (
            read_str(&self.0, cx.bb, "lifted: `object`"),
            self.1.get(cx.bb),
        ) {
            (Some(o), Ok(h)) => Status::from_bool(cx.ctx.lifted(&o, h)),
            _ => Status::Failure,
        }
    }
}

struct Upright(Input<String>, Input<f64>);

impl<E: ArmContext> Leaf<E> for Upright {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        match (
            read_str(&self.0, cx.bb, "upright: `object`"),
            self.1.get(cx.bb),
        ) {
            (Some(o), Ok(t)) => Status::from_bool(cx.ctx.upright(&o, t)),
            _ => Status::Failure,
        }
    }
}

/// Horizontal and vertical offset from an object's centre of the carried object's centre, or
/// of the grip point when `carrying` is empty.
fn offset_over(env: &(impl ArmView + ?Sized), object: &str, carrying: &str) -> Option<(f64, f64)> {
    let from = if carrying.is_empty() {
        env.grip_position()
    } else {
        env.estimated_position(carrying)?
    };
    let d = from - env.estimated_position(object)?;
    Some(((d.x * d.x + d.y * d.y).sqrt(), d.z))
}

struct Over {
    object: Input<String>,
    carrying: Input<String>,
    tolerance: Input<f64>,
}

impl<E: ArmContext> Leaf<E> for Over {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let (Some(o), Some(carry), Ok(tol)) = (
            read_str(&self.object, cx.bb, "over: `object`"),
            read_str(&self.carrying, cx.bb, "over: `carrying`"),
            self.tolerance.get(cx.bb),
        ) else {
            return Status::Failure;
        };
        // A held cube sits where the grasp left it, often a centimetre off the grip point:
        // what must be over the target is the cube.
        Status::from_bool(
            offset_over(cx.ctx, &o, &carry).is_some_and(|(xy, z)| xy < tol && z > 0.0),
        )
    }
}

struct Descended(DescendPorts);

impl<E: ArmContext> Leaf<E> for Descended {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let Some(d) = self.0.read(cx.bb, "descended") else {
            return Status::Failure;
        };
        Status::from_bool(
            descend_target(cx.ctx, &d.onto, &d.carrying, d.offset)
                .is_some_and(|t| (t - cx.ctx.grip_position()).norm() < d.tolerance),
        )
    }
}

pub(super) fn register<E: ArmContext>(r: &mut Registry<E>) -> Result<(), RegistryError> {
    r.register(
        KindSpec::condition(
            "holding",
            "succeeds while the gripper holds the object (the pads on its faces)",
        )
        .input::<String>("object", "object name")
        .naming(Names::Object),
        Arc::new(|a| Ok(Box::new(Holding(a.input("object")?)))),
    )?;
    r.register(
        KindSpec::condition(
            "gripper_closed_for",
            "succeeds once the gripper has been commanded closed for `ticks` control periods",
        )
        .input::<i64>("ticks", "control periods"),
        Arc::new(|a| Ok(Box::new(ClosedFor(a.input("ticks")?)))),
    )?;
    r.register(
        KindSpec::condition("on_top", "succeeds while `object` rests on `on`")
            .input::<String>("object", "the upper object")
            .naming(Names::Object)
            .input::<String>("on", "the lower object")
            .naming(Names::Object),
        Arc::new(|a| Ok(Box::new(OnTop(a.input("object")?, a.input("on")?)))),
    )?;
    r.register(
        KindSpec::condition(
            "touching",
            "succeeds while `object` and `with` are seen in contact (their boxes within 1 mm, widened by the sensor's noise)",
        )
        .input::<String>("object", "object name")
        .naming(Names::Object)
        .input::<String>("with", "the other object or fixture")
        .naming(Names::Object),
        Arc::new(|a| Ok(Box::new(Touching(a.input("object")?, a.input("with")?)))),
    )?;
    r.register(
        KindSpec::condition(
            "in_region",
            "succeeds while `object`'s centre is inside the scene's region `region`",
        )
        .input::<String>("object", "object name")
        .naming(Names::Object)
        .input::<String>(
            "region",
            "a region of the scene (`regions:`, or a bin's name)",
        )
        .naming(Names::Region),
        Arc::new(|a| Ok(Box::new(InRegion(a.input("object")?, a.input("region")?)))),
    )?;
    r.register(
        KindSpec::condition(
            "lifted",
            "succeeds while `object`'s centre is `height` above where it rests on the table",
        )
        .input::<String>("object", "object name")
        .naming(Names::Object)
        .input_or::<f64>("height", 0.05, "height above its resting height, m"),
        Arc::new(|a| Ok(Box::new(Lifted(a.input("object")?, a.input("height")?)))),
    )?;
    r.register(
        KindSpec::condition(
            "upright",
            "succeeds while `object`'s z axis is within `tolerance_rad` of the vertical",
        )
        .input::<String>("object", "object name")
        .naming(Names::Object)
        .input_or::<f64>("tolerance_rad", 0.1, "largest tilt, rad"),
        Arc::new(|a| {
            Ok(Box::new(Upright(
                a.input("object")?,
                a.input("tolerance_rad")?,
            )))
        }),
    )?;
    r.register(
        KindSpec::condition(
            "over",
            "succeeds while the grip point (or the carried object's centre) is within `tolerance` of the object's vertical axis, above its centre",
        )
        .input::<String>("object", "object name").naming(Names::Object)
        .input_or::<String>(
            "carrying",
            String::new(),
            "the object held, whose centre must be over it (empty: the grip point)",
        )
        .naming(Names::Object)
        .input_or::<f64>("tolerance", 0.01, "horizontal distance that counts as over it, m"),
        Arc::new(|a| {
            Ok(Box::new(Over {
                object: a.input("object")?,
                carrying: a.input("carrying")?,
                tolerance: a.input("tolerance")?,
            }))
        }),
    )?;
    r.register(
        DescendPorts::declare(KindSpec::condition(
            "descended",
            "succeeds while the grip point is within `tolerance` of where `descend` onto `onto` (carrying `carrying`) ends",
        )),
        Arc::new(|a| Ok(Box::new(Descended(DescendPorts::new(a)?)))),
    )?;
    Ok(())
}
