//! What an episode's plots are drawn from: the grip point and its goal, the finger gap, the
//! objects' true centres, the fingers' misalignment and clearance, the joints and whether the
//! goal holds, one entry a control period.

use super::{ArmEnv, ArmView};

/// What an episode's plots are drawn from, one entry a control period.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Simulated time, s.
    pub t_s: Vec<f64>,
    /// Grip point, world frame.
    pub grip: Vec<[f64; 3]>,
    /// OSC goal.
    pub goal: Vec<[f64; 3]>,
    /// Finger gap between the pads, m.
    pub gap: Vec<f64>,
    /// Each named object's centre, in name order.
    pub objects: Vec<Vec<[f64; 3]>>,
    /// Names of the objects in `objects`.
    pub names: Vec<String>,
    /// How far the fingers are from closing square to the focus object, degrees.
    pub misalign_deg: Vec<f64>,
    /// Joint positions.
    pub q: Vec<Vec<f64>>,
    /// Distance from the arm (every link but the fingers) and from each finger to the focus
    /// object, m.
    pub clearance: Vec<[f64; 3]>,
    /// Whether the scene's goal condition holds (its hold aside), each period.
    pub goal_holds: Vec<bool>,
    /// The goal condition as written, for the plot's legend (empty: the scene has none).
    pub goal_text: String,
}

impl ArmEnv {
    /// Starts recording a trace for plots.
    pub fn record_trace(&mut self) {
        let names = self.object_names();
        self.trace = Some(Trace {
            objects: vec![Vec::new(); names.len()],
            names,
            goal_text: self
                .goal
                .condition
                .as_ref()
                .map(ToString::to_string)
                .unwrap_or_default(),
            ..Trace::default()
        });
        self.record();
    }

    /// The trace recorded so far.
    pub fn trace(&self) -> Option<&Trace> {
        self.trace.as_ref()
    }

    pub(super) fn record(&mut self) {
        let t = self.world.time_s();
        let g = self.grip_position();
        let goal = self.osc.goal();
        let gap = self.finger_gap();
        let mis = self.finger_misalignment(&self.focus).to_degrees();
        let clear = match self.objects.get(&self.focus) {
            Some(id) => {
                let f = self.gripper.fingers();
                let others = (0..self.model.dof())
                    .filter(|b| !f.contains(b))
                    .map(|b| self.world.link_distance(self.robot, b, *id))
                    .fold(f64::INFINITY, f64::min);
                let finger = |k: usize| {
                    f.get(k)
                        .map_or(f64::NAN, |&b| self.world.link_distance(self.robot, b, *id))
                };
                [others, finger(0), finger(1)]
            }
            None => [f64::NAN; 3],
        };
        let names = self
            .trace
            .as_ref()
            .map(|tr| tr.names.clone())
            .unwrap_or_default();
        let hs: Vec<[f64; 3]> = names
            .iter()
            .map(|n| {
                self.truth()
                    .position(n)
                    .map_or([f64::NAN; 3], |p| [p.x, p.y, p.z])
            })
            .collect();
        let holds = self.truth().goal_holds();
        if let Some(tr) = self.trace.as_mut() {
            tr.goal_holds.push(holds);
            tr.t_s.push(t);
            tr.grip.push([g.x, g.y, g.z]);
            tr.goal.push([goal.x, goal.y, goal.z]);
            tr.gap.push(gap);
            tr.misalign_deg.push(mis);
            tr.clearance.push(clear);
            tr.q.push(self.world.robot_state(self.robot).q);
            for (h, v) in tr.objects.iter_mut().zip(hs) {
                h.push(v);
            }
        }
    }
}
