//! Every value of an arm scene checked before a world is built from it, each refusal naming its
//! field ([`ArmScene::check`]), and the names the robot fields give checked against its model
//! ([`ArmScene::check_robot`]).

use super::config::{ArmScene, BoxFixture, Fixture, MAX_HORIZON, MAX_SUBSTEPS, Rule};
use crate::robot::Model;
use crate::util::Checker;

impl ArmScene {
    /// Checks the robot fields that name parts of `model`: the arm's joints, the fingers, the
    /// tool frame and the hand's closing frame must exist in it, so a misspelt name is refused
    /// at load rather than failing every episode.
    pub fn check_robot(&self, model: &Model) -> Result<(), Vec<crate::util::FieldError>> {
        let mut c = Checker::new("robot");
        let r = &self.robot;
        let joints = || model.bodies.iter().map(|b| b.joint.as_str());
        let frames = || model.frames.iter().map(|f| f.name.as_str());
        let missing = |what: &str, name: &str, known: &mut dyn Iterator<Item = &str>| {
            let known: Vec<&str> = known.collect();
            let hint = crate::util::suggest(name, known.iter().copied())
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            format!(
                "robot `{}` has no {what} `{name}`{hint}; it has {}",
                model.name,
                known.join(", ")
            )
        };
        for (i, j) in r.arm_joints.iter().enumerate() {
            if model.joint_index(j).is_none() {
                c.fail(
                    &format!("arm_joints[{i}]"),
                    missing("joint", j, &mut joints()),
                );
            }
        }
        for (i, j) in r.fingers.iter().enumerate() {
            if model.joint_index(j).is_none() {
                c.fail(&format!("fingers[{i}]"), missing("joint", j, &mut joints()));
            }
        }
        if model.frame(&r.tool_frame).is_none() {
            c.fail("tool_frame", missing("frame", &r.tool_frame, &mut frames()));
        }
        if !r.hand.closing_frame.is_empty() && model.frame(&r.hand.closing_frame).is_none() {
            c.fail(
                "hand.closing_frame",
                missing("frame", &r.hand.closing_frame, &mut frames()),
            );
        }
        c.finish()
    }

    /// Why `placement.min_separation_m` cannot be met, if it cannot: an object drawn from a
    /// region must land that far from every object placed before it in a region or at a point,
    /// and no two points of their areas are that far apart.
    pub(super) fn separation_unmet(&self) -> Option<String> {
        let sep = self.placement.min_separation_m;
        if !sep.is_finite() || sep <= 0.0 {
            return None;
        }
        let default = self.default_region()?;
        // Each object's area (a point is an area of no size); None where it depends on another.
        let clutter = (0..self.clutter.count).map(|i| (format!("clutter{i}"), Some(default), true));
        let areas: Vec<(String, Option<[[f64; 2]; 2]>, bool)> = self
            .objects
            .iter()
            .map(|(n, o)| {
                let (area, drawn) = match &o.placement.rule {
                    Rule::At([x, y]) => (Some([[*x, *x], [*y, *y]]), false),
                    Rule::On(_) | Rule::Beside(_) => (None, false),
                    Rule::Uniform(region) => (Some(region.unwrap_or(default)), true),
                };
                (n.to_string(), area, drawn)
            })
            .chain(clutter)
            .collect();
        let farthest = |a: &[[f64; 2]; 2], b: &[[f64; 2]; 2]| {
            let dx = (a[0][1] - b[0][0]).abs().max((b[0][1] - a[0][0]).abs());
            let dy = (a[1][1] - b[1][0]).abs().max((b[1][1] - a[1][0]).abs());
            dx.hypot(dy)
        };
        for (i, (name, area, drawn)) in areas.iter().enumerate() {
            let (Some(a), true) = (area, drawn) else {
                continue;
            };
            for (other, b, _) in &areas[..i] {
                if let Some(b) = b
                    && farthest(a, b) < sep
                {
                    return Some(format!(
                        "{sep} m cannot be met: `{name}` is drawn where no point is farther than \
                         {:.3} m from `{other}`",
                        farthest(a, b)
                    ));
                }
            }
        }
        None
    }

    /// Checks every value; each failure names its field's path.
    pub fn check(&self) -> Result<(), Vec<crate::util::FieldError>> {
        let mut c = Checker::new("");
        self.check_robot_values(&mut c);
        self.check_tables(&mut c);
        self.check_placement(&mut c);
        self.check_objects(&mut c);
        self.check_starts(&mut c);
        self.check_statics(&mut c);
        self.check_start_and_goal(&mut c);
        if let Some(o) = &self.outside {
            c.under("outside", |c| o.check(self, c));
        }
        if let Some(r) = &self.ros2 {
            c.under("ros2", |c| r.check(c));
        }
        c.finish()
    }

    /// The robot's own values (its names are checked against its model in `check_robot`).
    fn check_robot_values(&self, c: &mut Checker) {
        let r = &self.robot;
        c.under("robot", |c| {
            c.finite_all("base", &r.base);
            c.finite_all("base_rpy", &r.base_rpy);
            c.finite_all("q0", &r.q0);
            if r.q0.len() != r.arm_joints.len() {
                c.fail(
                    "q0",
                    format!(
                        "{} values for {} arm joints",
                        r.q0.len(),
                        r.arm_joints.len()
                    ),
                );
            }
            if r.arm_joints.is_empty() {
                c.fail("arm_joints", "name at least one joint");
            }
            c.non_negative("q0_noise_rad", r.q0_noise_rad);
            c.non_negative("friction", r.friction);
            c.under("hand", |c| r.hand.check(c));
            c.under("osc", |c| {
                r.osc.check(c);
                // Empty: the URDF's effort limits, one per arm joint.
                let n = r.osc.torque_limits.len();
                if n != 0 && n != r.arm_joints.len() {
                    c.fail(
                        "torque_limits",
                        format!(
                            "{n} values for {} arm joints (or none: the URDF's effort limits)",
                            r.arm_joints.len()
                        ),
                    );
                }
            });
            c.under("gripper", |c| r.gripper.check(c));
        });
    }

    /// The tables.
    fn check_tables(&self, c: &mut Checker) {
        if self.tables.is_empty() {
            c.fail("tables", "a scene needs at least one table");
        }
        for (name, t) in self.tables.iter() {
            c.under(&format!("tables.{name}"), |c| {
                c.finite_all("centre", &t.centre);
                c.finite("top_z", t.top_z);
                c.positive_all("half", &t.half);
                c.non_negative("friction", t.friction);
            });
        }
    }

    /// The placement rules, and whether their separation can be met.
    fn check_placement(&self, c: &mut Checker) {
        let p = &self.placement;
        let table_half = self
            .tables
            .0
            .first()
            .map_or(f64::INFINITY, |(_, t)| t.half[0].min(t.half[1]));
        c.under("placement", |c| {
            c.non_negative("range_m", p.range_m);
            if p.range_m.is_finite() && p.range_m >= table_half {
                c.fail(
                    "range_m",
                    format!(
                        "{} m must be in [0, {table_half}) (on the table)",
                        p.range_m
                    ),
                );
            }
            c.non_negative("min_separation_m", p.min_separation_m);
            if p.attempts == 0 || p.attempts > 1_000_000 {
                c.fail(
                    "attempts",
                    format!("{} must be from 1 to 1000000", p.attempts),
                );
            }
            c.non_negative("drop_m", p.drop_m);
            if let Some(why) = self.separation_unmet() {
                c.fail("min_separation_m", why);
            }
        });
    }

    /// Each object: shape, mass, colour and where it is placed (on or beside one before it).
    fn check_objects(&self, c: &mut Checker) {
        let names = self.object_names();
        for (i, (name, o)) in self.objects.iter().enumerate() {
            c.under(&format!("objects.{name}"), |c| {
                c.under("shape", |c| o.shape.check(c));
                c.positive("mass_kg", o.mass_kg);
                c.non_negative("friction", o.friction);
                if let Some(col) = o.colour {
                    c.fraction_all("colour", &col);
                }
                let pl = &o.placement;
                c.under("placement", |c| {
                    if let Some(y) = pl.yaw {
                        c.range("yaw", y);
                    }
                    let earlier = &names[..i];
                    let placed_before = |other: &str| earlier.iter().any(|n| n == other);
                    let not_before = format!("is not an object placed before `{name}`");
                    match &pl.rule {
                        Rule::Uniform(Some([x, y])) => {
                            c.range("region[0]", *x);
                            c.range("region[1]", *y);
                        }
                        Rule::Uniform(None) => {}
                        Rule::At(a) => {
                            c.finite_all("at", a);
                        }
                        Rule::On(on) => match self.fixtures.get(on) {
                            Some(f) => {
                                let top = self.tables.0.first().map_or(0.0, |(_, t)| t.top_z);
                                let (_, room) = f.support(top);
                                let rad = o.shape.radius_xy();
                                if rad > room {
                                    c.fail(
                                        "on",
                                        format!(
                                            "`{name}` reaches {rad:.3} m from its centre at some \
                                             yaw and does not fit on `{on}`, whose surface \
                                             reaches {room:.3} m from its centre at its narrowest"
                                        ),
                                    );
                                }
                            }
                            None if !placed_before(on) => {
                                c.fail("on", format!("`{on}` {not_before}, nor a fixture"));
                            }
                            None => {}
                        },
                        Rule::Beside(b) => {
                            if !placed_before(&b.object) {
                                c.fail("beside.object", format!("`{}` {not_before}", b.object));
                            }
                            c.non_negative("beside.distance_m", b.distance_m);
                        }
                    }
                });
            });
        }
    }

    /// Every object drawn in a region or set at a point starts on the first table and clear
    /// of the fixtures standing on it (the default region's objects and the clutter are the
    /// `placement.range_m` rule's).
    fn check_starts(&self, c: &mut Checker) {
        let Some(default) = self.default_region() else {
            return;
        };
        let held = self.start.in_hand.as_deref();
        let mut default_failed = false;
        let clutter = (self.clutter.count > 0).then_some(("clutter0", &self.clutter.shape));
        let objects = self
            .objects
            .iter()
            .filter(|(n, _)| Some(*n) != held)
            .map(|(n, o)| (n, &o.shape, Some(&o.placement.rule)));
        for (name, shape, rule) in objects.chain(clutter.map(|(n, s)| (n, s, None))) {
            let (field, area) = match rule {
                Some(Rule::Uniform(Some(r))) => (format!("objects.{name}.placement.region"), *r),
                Some(Rule::At([x, y])) => {
                    (format!("objects.{name}.placement.at"), [[*x, *x], [*y, *y]])
                }
                Some(Rule::Uniform(None)) | None if !default_failed => {
                    ("placement.range_m".to_owned(), default)
                }
                _ => continue,
            };
            // Non-finite values are their own field's error.
            if area.iter().flatten().any(|v| !v.is_finite()) || area[0][0] > area[0][1] {
                continue;
            }
            if let Some(why) = self.start_unsafe(name, shape, &area) {
                default_failed |= field == "placement.range_m";
                c.fail(&field, why);
            }
        }
    }

    /// Clutter, fixtures and regions.
    fn check_statics(&self, c: &mut Checker) {
        let names = self.object_names();
        c.under("clutter", |c| {
            c.under("shape", |c| self.clutter.shape.check(c));
            c.positive("mass_kg", self.clutter.mass_kg);
            if let Some(col) = self.clutter.colour {
                c.fraction_all("colour", &col);
            }
            if self.clutter.count > 100 {
                c.fail(
                    "count",
                    format!("{} bricks: at most 100", self.clutter.count),
                );
            }
        });
        for (name, f) in self.fixtures.iter() {
            c.under(&format!("fixtures.{name}"), |c| match f {
                Fixture::Box(BoxFixture { at, half, yaw }) => c.under("box", |c| {
                    c.finite_all("at", at);
                    c.positive_all("half", half);
                    c.finite("yaw", *yaw);
                }),
                Fixture::Bin(b) => c.under("bin", |c| {
                    c.finite_all("centre", &b.centre);
                    c.positive_all("inner_half", &b.inner_half);
                    c.positive("height", b.height);
                    c.positive("wall", b.wall);
                    c.positive("floor", b.floor);
                }),
            });
            if names.iter().any(|n| n == name) {
                c.fail(&format!("fixtures.{name}"), "an object has the same name");
            }
            if self.tables.get(name).is_some() {
                c.fail(&format!("fixtures.{name}"), "a table has the same name");
            }
        }
        for (name, _) in self.objects.iter() {
            if self.tables.get(name).is_some() {
                c.fail(
                    &format!("objects.{name}"),
                    "a table has the same name (a leaf or goal naming it would mean either)",
                );
            }
        }
        for (name, r) in self.regions.iter() {
            if let Some(Fixture::Bin(_)) = self.fixtures.get(name) {
                c.fail(
                    &format!("regions.{name}"),
                    format!(
                        "the bin `{name}` gives a region of this name already (its inside), \
                         which this one would shadow; name it otherwise"
                    ),
                );
            }
            c.under(&format!("regions.{name}"), |c| {
                c.finite_all("centre", &r.centre);
                c.non_negative_all("half", &r.half);
                if let Some(col) = r.colour {
                    c.fraction_all("colour", &col);
                }
            });
        }
    }

    /// The focus, the start, the goal, the control rate, the horizon and the physics.
    fn check_start_and_goal(&self, c: &mut Checker) {
        let names = self.object_names();
        self.faults.check(c);
        if let Some(f) = &self.focus
            && !names.contains(f)
        {
            c.fail("focus", format!("`{f}` is not an object of the scene"));
        }
        if let Some(h) = &self.start.in_hand {
            match self.objects.get(h) {
                None => c.fail(
                    "start.in_hand",
                    format!("`{h}` is not an object of the scene"),
                ),
                // It starts with its y along the closing axis, between the open pads.
                Some(o) if 2.0 * o.shape.half()[1] >= self.robot.hand.open_gap_m => c.fail(
                    "start.in_hand",
                    format!(
                        "`{h}` is {:.4} m wide across the fingers (twice its half size along \
                         y), and the open hand's pads are {} m apart (robot.hand.open_gap_m): \
                         it cannot start between them",
                        2.0 * o.shape.half()[1],
                        self.robot.hand.open_gap_m
                    ),
                ),
                Some(_) => {}
            }
        }
        c.under("goal", |c| {
            c.non_negative("hold_s", self.goal.hold_s);
            let horizon_s = self.horizon as f64 / self.control_hz;
            if self.goal.hold_s > horizon_s {
                c.fail(
                    "hold_s",
                    format!(
                        "a {} s hold is longer than the episode's horizon ({} periods at {} Hz: \
                         {horizon_s} s)",
                        self.goal.hold_s, self.horizon, self.control_hz
                    ),
                );
            }
            if let Some(g) = &self.goal.condition {
                c.under("condition", |c| g.check(c));
            }
        });
        c.positive("control_hz", self.control_hz);
        if self.horizon == 0 {
            c.fail("horizon", "0 control periods: an episode runs at least one");
        } else if self.horizon > MAX_HORIZON {
            c.fail(
                "horizon",
                format!("{} control periods: at most {MAX_HORIZON}", self.horizon),
            );
        }
        c.under("sim", |c| self.sim.check(c));
        if self.control_hz > 0.0 && self.sim.dt_s > 0.0 && self.control_hz.is_finite() {
            let n = (1.0 / self.control_hz / self.sim.dt_s).round();
            if n < 1.0 {
                c.fail(
                    "control_hz",
                    format!(
                        "{} Hz is not a rate slower than the physics",
                        self.control_hz
                    ),
                );
            } else if n > MAX_SUBSTEPS {
                c.fail(
                    "control_hz",
                    format!(
                        "{} Hz takes {n} physics steps a period: at most {MAX_SUBSTEPS}",
                        self.control_hz
                    ),
                );
            } else if let Some(why) = crate::util::substeps_unwhole(self.control_hz, self.sim.dt_s)
            {
                c.fail("control_hz", why);
            }
        }
        if let Some(g) = self.goal.condition.as_ref() {
            self.check_goal_names(g, c);
        }
    }

    /// Checks that the objects and regions `goal` names are the scene's; names still written
    /// as blackboard keys (`{source}`) are left for when a tree resolves them.
    pub fn check_goal_names(&self, goal: &crate::task::Condition, c: &mut Checker) {
        let (mut objects, mut regions) = (Vec::new(), Vec::new());
        goal.names(&mut objects, &mut regions);
        // A name the goal reads twice (`source` in `on_top` and in `holding`) is one error.
        for names in [&mut objects, &mut regions] {
            names.sort();
            names.dedup();
        }
        // A fixture is a thing to rest on or touch (`on_top: {on: shelf}`, `touching`).
        let (known, known_regions) = (self.sighted_names(), self.region_names());
        for o in objects
            .iter()
            .filter(|o| !o.starts_with('{') && !known.contains(o))
        {
            c.fail(
                "goal.condition",
                format!(
                    "`{o}` is not an object or fixture of the scene (it has {})",
                    known.join(", ")
                ),
            );
        }
        for r in regions
            .iter()
            .filter(|r| !r.starts_with('{') && !known_regions.contains(r))
        {
            c.fail(
                "goal.condition",
                format!("`{r}` is not a region of the scene"),
            );
        }
    }
}
