//! Motion primitives: `prime` (to a point above an object), `descend` (onto it), `ascend` (to a
//! height above the table). Each tick commands a step proportional to the remaining error, so
//! the grip point converges on a target recomputed from the object's current pose.
//!
//! | leaf | Success | Failure | Running |
//! | --- | --- | --- | --- |
//! | prime | within `tolerance` of the point `height` above the object | the object is unknown, or the `carrying` object is no longer held | otherwise |
//! | descend | within `tolerance` of the object's centre (+ stacking offset) | the object is unknown, or the `carrying` object is no longer held | otherwise |
//! | ascend | at `height` above the table (with `clearance`: and that far above the tallest object under the hand) | `holding` was given and is no longer held | otherwise |
//!
//! With `clearance` > 0, `prime` keeps the hand (its finger tips, or the bottom of what it
//! carries) that far above every object near the straight way to its target: it rises first
//! while below that height, crosses at it and comes down once over the target. A tower built
//! beside the next pick is then passed over, not swept through.

use std::sync::Arc;

use nalgebra::Vector3;

use super::super::read_str;
use super::ArmContext;
use crate::bt::{
    Blackboard, Input, KindSpec, Leaf, LeafArgs, LeafContext, Names, Registry, RegistryError,
    Status,
};
use crate::task::ArmView;

/// Commands a step toward `target` and returns the remaining distance. Vertical motion waits
/// while the grip point is more than `xy_first` m off horizontally (descending onto a cube
/// before being over it lands the fingers on top of it), and is limited to `z_speed` of full
/// scale.
pub(crate) fn drive_with(
    env: &mut (impl ArmView + ?Sized),
    target: &Vector3<f64>,
    xy_first: f64,
    z_speed: f64,
) -> f64 {
    let e = target - env.grip_position();
    let step = env.osc_max_step();
    let exy = (e.x * e.x + e.y * e.y).sqrt();
    let z = if exy > xy_first {
        0.0
    } else {
        (e.z / step).clamp(-z_speed, z_speed)
    };
    env.set_motion([e.x / step, e.y / step, z]);
    e.norm()
}

/// Commands a step toward `target` in all axes at once.
pub(crate) fn drive(env: &mut (impl ArmView + ?Sized), target: &Vector3<f64>) -> f64 {
    drive_with(env, target, f64::INFINITY, 1.0)
}

/// True if an object is being carried (`carrying` not empty) and the pads no longer hold it:
/// driving the grip point to where a dropped cube's centre should be sends the arm after the
/// cube (seen: a cube squeezed out of the fingers on a tower, the arm then flailing 2 m up).
fn dropped(env: &(impl ArmView + ?Sized), carrying: &str) -> bool {
    !carrying.is_empty() && !env.holding(carrying)
}

/// Where the grip point must go for the point `carried` is at (the grip point itself when
/// nothing is carried) to reach `goal`: a grasped cube is rarely centred on the grip point.
fn grip_target(env: &(impl ArmView + ?Sized), goal: Vector3<f64>, carrying: &str) -> Vector3<f64> {
    goal - carried_offset(env, carrying).unwrap_or_default()
}

/// The carried object's centre relative to the grip point, if one is carried.
fn carried_offset(env: &(impl ArmView + ?Sized), carrying: &str) -> Option<Vector3<f64>> {
    env.estimated_position(carrying)
        .filter(|_| !carrying.is_empty())
        .map(|c| c - env.grip_position())
}

/// How far below the grip point the hand reaches now, m: its finger tips, or the carried
/// object's bottom if lower.
fn hand_drop(env: &(impl ArmView + ?Sized), carrying: &str) -> f64 {
    let t = env.tool_pose();
    let [lo, hi] = env.fingers_z();
    let tips = (t * nalgebra::Point3::new(0.0, 0.0, lo))
        .z
        .min((t * nalgebra::Point3::new(0.0, 0.0, hi)).z);
    let g = env.grip_position();
    let mut drop = g.z - tips;
    if !carrying.is_empty()
        && let (Some(c), Some(h)) = (env.estimated_position(carrying), env.object_half(carrying))
    {
        drop = drop.max(g.z - (c.z - h[0].max(h[1]).max(h[2])));
    }
    drop.max(0.0)
}

/// The highest top of the objects (the carried one apart) whose footprint comes within
/// `reach` m of the horizontal segment from `from` to `to`; `None` if none does. An object's
/// top is its centre plus its largest half extent, so a tipped one counts at its worst.
fn tallest_near(
    env: &(impl ArmView + ?Sized),
    from: &Vector3<f64>,
    to: &Vector3<f64>,
    reach: f64,
    carrying: &str,
) -> Option<f64> {
    let (a, b) = (from.xy(), to.xy());
    let ab = b - a;
    let mut top: Option<f64> = None;
    for name in env.object_names() {
        if name == carrying {
            continue;
        }
        let (Some(p), Some(h)) = (env.estimated_position(&name), env.object_half(&name)) else {
            continue;
        };
        let u = if ab.norm_squared() > 0.0 {
            ((p.xy() - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = (p.xy() - (a + ab * u)).norm();
        if d < reach + h[0].hypot(h[1]) {
            let t = p.z + h[0].max(h[1]).max(h[2]);
            top = Some(top.map_or(t, |m: f64| m.max(t)));
        }
    }
    top
}

/// The grip point's height that keeps the hand (and what it carries) `clearance` m above every
/// object near the way from the grip point to `to`; `None` with no clearance asked or nothing
/// near.
fn clear_height(
    env: &(impl ArmView + ?Sized),
    to: &Vector3<f64>,
    clearance: f64,
    carrying: &str,
) -> Option<f64> {
    if clearance <= 0.0 {
        return None;
    }
    let g = env.grip_position();
    let carried = (!carrying.is_empty())
        .then(|| env.object_half(carrying))
        .flatten()
        .map_or(0.0, |h| h[0].hypot(h[1]));
    // The hand's footprint: the open fingers' half-gap and a pad, or what it carries.
    let reach = (env.open_gap() / 2.0 + 2.0 * env.pad_half_width()).max(carried);
    let top = tallest_near(env, &g, to, reach, carrying)?;
    Some(top + clearance + hand_drop(env, carrying))
}

/// The point to drive toward on the way to `target` clearing what is near the path at `safe`
/// (the grip point's height): straight up first while below it, then across at it, then down
/// onto the target once over it.
fn clear_waypoint(env: &(impl ArmView + ?Sized), target: &Vector3<f64>, safe: f64) -> Vector3<f64> {
    let g = env.grip_position();
    let exy = (target.xy() - g.xy()).norm();
    if exy < 0.02 || safe <= target.z.min(g.z) {
        *target
    } else if g.z < safe - 0.01 {
        Vector3::new(g.x, g.y, safe)
    } else {
        Vector3::new(target.x, target.y, safe.max(target.z))
    }
}

struct Prime {
    above: Input<String>,
    height: Input<f64>,
    carrying: Input<String>,
    tolerance: Input<f64>,
    align: Input<bool>,
    clearance: Input<f64>,
}

impl<E: ArmContext> Leaf<E> for Prime {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let (Some(name), Some(carry), Ok(h), Ok(tol), Ok(align), Ok(clearance)) = (
            read_str(&self.above, cx.bb, "prime: `above`"),
            read_str(&self.carrying, cx.bb, "prime: `carrying`"),
            self.height.get(cx.bb),
            self.tolerance.get(cx.bb),
            self.align.get(cx.bb),
            self.clearance.get(cx.bb),
        ) else {
            return Status::Failure;
        };
        let Some(p) = cx.ctx.estimated_position(&name) else {
            return Status::Failure;
        };
        if dropped(cx.ctx, &carry) {
            return Status::Failure;
        }
        if carry.is_empty() && align {
            cx.ctx.align_fingers_with(&name);
        }
        let offset = carried_offset(cx.ctx, &carry);
        let target = p + Vector3::new(0.0, 0.0, h) - offset.unwrap_or_default();
        let d = match clear_height(cx.ctx, &target, clearance, &carry) {
            Some(safe) => {
                let w = clear_waypoint(cx.ctx, &target, safe);
                drive(cx.ctx, &w);
                (target - cx.ctx.grip_position()).norm()
            }
            None => drive(cx.ctx, &target),
        };
        if d < tol {
            Status::Success
        } else {
            Status::Running
        }
    }
}

/// `descend`'s ports, shared with the `descended` condition so that the two read the same
/// end point of the descent.
pub(crate) struct DescendPorts {
    onto: Input<String>,
    carrying: Input<String>,
    tolerance: Input<f64>,
    offset: Input<f64>,
}

/// What `descend` and `descended` read: the object, the carried one (empty: none), the
/// tolerance, and how far above the usual end point the descent ends.
pub(crate) struct Descent {
    pub(crate) onto: String,
    pub(crate) carrying: String,
    pub(crate) tolerance: f64,
    pub(crate) offset: f64,
}

impl DescendPorts {
    /// Declares `onto`, `carrying` and `tolerance` on a kind.
    pub(crate) fn declare(spec: KindSpec) -> KindSpec {
        spec.input::<String>("onto", "object name")
            .naming(Names::Object)
            .input_or::<String>(
                "carrying",
                String::new(),
                "the object held, to stack it on top (empty: none)",
            )
            .naming(Names::Object)
            .input_or::<f64>("tolerance", 0.005, "distance that counts as arrived, m")
            .input_or::<f64>(
                "offset",
                0.0,
                "end this far above where the descent usually ends, m (a taller grip, a softer release)",
            )
    }

    pub(crate) fn new(a: &LeafArgs<'_>) -> Result<Self, crate::bt::LeafError> {
        Ok(DescendPorts {
            onto: a.input("onto")?,
            carrying: a.input("carrying")?,
            tolerance: a.input("tolerance")?,
            offset: a.input("offset")?,
        })
    }

    /// The ports' values; `None` if one cannot be read (logged under `kind`).
    pub(crate) fn read(&self, bb: &Blackboard, kind: &str) -> Option<Descent> {
        let onto = read_str(&self.onto, bb, format_args!("{kind}: `onto`"))?;
        let carrying = read_str(&self.carrying, bb, format_args!("{kind}: `carrying`"))?;
        Some(Descent {
            onto,
            carrying,
            tolerance: self.tolerance.get(bb).ok()?,
            offset: self.offset.get(bb).ok()?,
        })
    }
}

struct Descend {
    ports: DescendPorts,
}

impl<E: ArmContext> Leaf<E> for Descend {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let Some(Descent {
            onto: name,
            carrying: carry,
            tolerance: tol,
            offset,
        }) = self.ports.read(cx.bb, "descend")
        else {
            return Status::Failure;
        };
        let Some(target) = descend_target(cx.ctx, &name, &carry, offset) else {
            return Status::Failure;
        };
        if dropped(cx.ctx, &carry) {
            return Status::Failure;
        }
        if carry.is_empty() {
            cx.ctx.align_fingers_with(&name);
        }
        // Going down onto a cube waits for the fingers to be turned square to it (3°).
        let square = !carry.is_empty() || cx.ctx.finger_misalignment(&name) < 0.05;
        let d = drive_with(cx.ctx, &target, if square { 0.004 } else { 0.0 }, 0.4);
        if d < tol {
            Status::Success
        } else {
            Status::Running
        }
    }
}

/// Where `descend` onto `onto` (carrying `carrying`, empty: nothing) takes the grip point: onto
/// the object's centre, or, carrying a cube, to where that cube's bottom is 3 mm above the top
/// face, so it drops flat. `None` if an object is unknown.
pub(crate) fn descend_target(
    env: &(impl ArmView + ?Sized),
    onto: &str,
    carrying: &str,
    offset: f64,
) -> Option<Vector3<f64>> {
    let up = Vector3::new(0.0, 0.0, offset);
    Some(grip_target(
        env,
        descend_goal(env, onto, carrying)? + up,
        carrying,
    ))
}

/// Where the carried object's centre (or the grip point) goes: the object's centre, or 3 mm
/// clear above its top face for a carried one.
fn descend_goal(env: &(impl ArmView + ?Sized), onto: &str, carrying: &str) -> Option<Vector3<f64>> {
    let p = env.estimated_position(onto)?;
    let h = env.object_half(onto)?;
    let offset = match env.object_half(carrying) {
        Some(c) if !carrying.is_empty() => h[2] + c[2] + 0.003,
        _ => 0.0,
    };
    Some(p + Vector3::new(0.0, 0.0, offset))
}

struct Ascend {
    height: Input<f64>,
    holding: Input<String>,
    clearance: Input<f64>,
    target: Vector3<f64>,
}

impl<E: ArmContext> Leaf<E> for Ascend {
    fn on_start(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let (Ok(h), Ok(clearance), Some(held)) = (
            self.height.get(cx.bb),
            self.clearance.get(cx.bb),
            read_str(&self.holding, cx.bb, "ascend: `holding`"),
        ) else {
            return Status::Failure;
        };
        let g = cx.ctx.grip_position();
        let mut z = cx.ctx.table_top_z() + h;
        // Over a tower, the height above the table may be inside it: clear its top instead.
        if let Some(safe) = clear_height(cx.ctx, &g, clearance, &held) {
            z = z.max(safe);
        }
        self.target = Vector3::new(g.x, g.y, z);
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let Some(held) = read_str(&self.holding, cx.bb, "ascend: `holding`") else {
            return Status::Failure;
        };
        if !held.is_empty() && !cx.ctx.holding(&held) {
            return Status::Failure;
        }
        let d = drive_with(cx.ctx, &self.target, f64::INFINITY, 0.5);
        if d < 0.01 {
            Status::Success
        } else {
            Status::Running
        }
    }
}

pub(super) fn register<E: ArmContext>(r: &mut Registry<E>) -> Result<(), RegistryError> {
    r.register(
        KindSpec::action("prime", "moves the grip point to `height` above an object")
            .input::<String>("above", "object name")
            .naming(Names::Object)
            .input_or::<f64>("height", 0.10, "height above the object's centre, m")
            .input_or::<String>(
                "carrying",
                String::new(),
                "the object held: bring its centre, not the grip point, above (empty: none)",
            )
            .naming(Names::Object)
            .input_or::<f64>("tolerance", 0.01, "distance that counts as arrived, m")
            .input_or::<bool>(
                "align",
                true,
                "turn the wrist so the fingers close square to the object's faces (false: the wrist holds its orientation)",
            )
            .input_or::<f64>(
                "clearance",
                0.0,
                "keep the hand and what it carries this far above every object near the way, rising first and coming down over the target, m (0: straight there)",
            ),
        Arc::new(|a| {
            Ok(Box::new(Prime {
                above: a.input("above")?,
                height: a.input("height")?,
                carrying: a.input("carrying")?,
                tolerance: a.input("tolerance")?,
                align: a.input("align")?,
                clearance: a.input("clearance")?,
            }))
        }),
    )?;
    r.register(
        DescendPorts::declare(KindSpec::action("descend", "moves the grip point onto an object's centre, or onto its top face with a carried object")),
        Arc::new(|a| {
            Ok(Box::new(Descend {
                ports: DescendPorts::new(a)?,
            }))
        }),
    )?;
    r.register(
        KindSpec::action("ascend", "raises the grip point to `height` above the table; with `holding`, fails if that object is dropped")
            .input_or::<f64>("height", 0.15, "height above the table top, m")
            .input_or::<String>("holding", String::new(), "object that must stay held (empty: none)")
            .naming(Names::Object)
            .input_or::<f64>("clearance", 0.0, "and at least this far above the tallest object under the hand, m (0: the height alone)"),
        Arc::new(|a| Ok(Box::new(Ascend { height: a.input("height")?, holding: a.input("holding")?, clearance: a.input("clearance")?, target: Vector3::zeros() }))),
    )?;
    Ok(())
}
