//! The arm world as it is ([`ArmTruth`]): true poses and contacts, which the referee judges by
//! and the recorders, rewards and plots read, and never a leaf. `judge` is the referee: the
//! scene's goal condition on the truth once the tree has finished, held for `goal.hold_s`.

use nalgebra::{Isometry3, Vector3};

use super::{ArmCommand, ArmEnv, ArmView, predicates};
use crate::task::{Fault, Verdict};

/// The true view of an arm world: what is, not what the robot observes.
#[derive(Clone, Copy)]
pub struct ArmTruth<'a>(&'a ArmEnv);

impl ArmTruth<'_> {
    /// A named object's true pose.
    pub fn pose(&self, name: &str) -> Option<Isometry3<f64>> {
        let e = self.0;
        e.objects.get(name).map(|id| e.world.object_pose(*id))
    }

    /// A named object's true centre.
    pub fn position(&self, name: &str) -> Option<Vector3<f64>> {
        self.pose(name).map(|p| p.translation.vector)
    }

    /// True if both fingers touch the named object (within 1 mm).
    pub fn holding(&self, name: &str) -> bool {
        let e = self.0;
        let Some(id) = e.objects.get(name) else {
            return false;
        };
        e.gripper
            .fingers()
            .iter()
            .all(|&f| e.world.link_touches(e.robot, f, *id))
    }

    /// True if two named objects touch.
    pub fn touching(&self, a: &str, b: &str) -> bool {
        let e = self.0;
        match (e.objects.get(a), e.objects.get(b)) {
            (Some(x), Some(y)) => e.world.objects_touch(*x, *y),
            _ => false,
        }
    }

    /// True if `a` rests on `b`: touching it, centred over its top face and at the stacked
    /// height.
    pub fn on_top(&self, a: &str, b: &str) -> bool {
        let e = self.0;
        predicates::stacked(
            self.position(a),
            self.position(b),
            e.object_half(a),
            e.object_half(b),
            f64::INFINITY,
        ) && self.touching(a, b)
    }

    /// True if the object's centre is inside the named region.
    pub fn in_region(&self, object: &str, region: &str) -> bool {
        predicates::in_region(self.position(object), self.0.region(region))
    }

    /// True if the object's centre is at least `height` above where it would rest on the table.
    pub fn lifted(&self, object: &str, height: f64) -> bool {
        let e = self.0;
        predicates::lifted(
            self.position(object),
            e.object_half(object),
            e.table_top_z,
            height,
        )
    }

    /// True if the object's own z axis is within `tolerance_rad` of the vertical.
    pub fn upright(&self, object: &str, tolerance_rad: f64) -> bool {
        predicates::upright(self.pose(object), tolerance_rad)
    }

    /// True if the scene's goal condition holds now (its hold aside); false without one.
    pub fn goal_holds(&self) -> bool {
        self.0
            .goal
            .condition
            .as_ref()
            .is_some_and(|c| c.holds(self))
    }
}

impl ArmEnv {
    /// The world as it is, for the referee, recorders, rewards and plots.
    pub fn truth(&self) -> ArmTruth<'_> {
        ArmTruth(self)
    }

    /// The referee: the goal condition on the truth once the tree has finished; if it holds,
    /// held for `goal.hold_s` with the arm standing still (and, by default, let go), calling
    /// `stepped` after each period of the hold.
    pub(super) fn judge_goal(
        &mut self,
        tree_succeeded: bool,
        stepped: &mut dyn FnMut(&ArmEnv),
    ) -> Verdict {
        let goal = self.goal.clone();
        let Some(cond) = goal.condition else {
            return Verdict {
                success: tree_succeeded,
                detail: String::new(),
                failed: (!tree_succeeded).then(|| crate::task::TREE_UNSUCCESSFUL.to_owned()),
            };
        };
        let mut failed = if tree_succeeded {
            cond.why_not(&self.truth()).map(|c| format!("{c} is false"))
        } else {
            Some(crate::task::TREE_UNSUCCESSFUL.to_owned())
        };
        if failed.is_none() && goal.hold_s > 0.0 {
            if goal.release {
                self.set_command(ArmCommand {
                    delta: [0.0; 3],
                    grip: -1.0,
                });
            } else {
                self.set_motion([0.0; 3]);
            }
            // Never longer than the horizon (the check refuses such a hold; a hold from a
            // value that slipped past it still ends).
            let periods = ((goal.hold_s / self.control_dt_s()).round() as u64).min(self.horizon);
            let t0 = self.world.time_s();
            for _ in 0..periods {
                self.step();
                stepped(self);
                if let Some(f) = &self.fault {
                    failed = Some(Fault::to_string(f));
                    break;
                }
                if failed.is_none()
                    && let Some(c) = cond.why_not(&self.truth())
                {
                    failed = Some(format!(
                        "{c} became false {:.2} s into the {} s hold",
                        self.world.time_s() - t0,
                        goal.hold_s
                    ));
                }
            }
        }
        if let Some(why) = failed.as_mut() {
            for (name, t) in &self.fallen {
                why.push_str(&format!("; `{name}` fell off the table at t = {t:.2} s"));
            }
        }
        let mut detail = Vec::new();
        cond.detail(&self.truth(), &mut detail);
        Verdict {
            success: failed.is_none(),
            detail: detail.join(" "),
            failed,
        }
    }
}
