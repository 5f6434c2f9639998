//! The puck's motion on the air-hockey table as the scene simulates it: velocity decaying
//! exponentially per axis, reflected off the rims and the goal posts' edges with a restitution
//! (frictionless rims keep the tangential velocity), leaving the table through a goal mouth.
//! Skills predict with it; a test checks it against the simulated puck.

use nalgebra::Vector2;

/// The table as the puck's centre sees it.
#[derive(Clone, Copy, Debug)]
pub struct PuckModel {
    /// Velocity decay along x and y, 1/s.
    pub damping: [f64; 2],
    /// Normal restitution at the rims.
    pub restitution: f64,
    /// Farthest the centre gets from the table centre along x and y (the rim minus the radius).
    pub bound: [f64; 2],
    /// Half the goal width; a centre with |y| below this minus the radius passes the end rim.
    pub goal_half: f64,
    /// Puck radius, m.
    pub radius: f64,
}

/// A predicted puck state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PuckState {
    /// Time from now, s.
    pub t: f64,
    /// Centre, m.
    pub p: Vector2<f64>,
    /// Velocity, m/s.
    pub v: Vector2<f64>,
}

impl PuckModel {
    /// Whether the puck at (p, v) leaves the table through the goal at the negative-x end
    /// (the robot's own) within `horizon` s, as predicted every 10 ms.
    pub fn reaches_own_goal(&self, p: Vector2<f64>, v: Vector2<f64>, horizon: f64) -> bool {
        self.predict(p, v, 0.01, horizon)
            .last()
            .is_some_and(|s| self.through_own_goal(s))
    }

    /// Whether a predicted state is out of the table through the own goal: the last state of a
    /// [`PuckModel::predict`] that leaves through it.
    pub fn through_own_goal(&self, s: &PuckState) -> bool {
        s.p.x < -(self.bound[0] + self.radius)
    }

    /// The states every `dt` s for `horizon` s from (p, v), stopping once the puck leaves the
    /// table through a goal.
    pub fn predict(
        &self,
        p: Vector2<f64>,
        v: Vector2<f64>,
        dt: f64,
        horizon: f64,
    ) -> Vec<PuckState> {
        let n = (horizon / dt).ceil() as usize;
        let mut out = Vec::with_capacity(n + 1);
        let (mut p, mut v) = (p, v);
        out.push(PuckState { t: 0.0, p, v });
        let decay = [(-self.damping[0] * dt).exp(), (-self.damping[1] * dt).exp()];
        for k in 1..=n {
            p += v * dt;
            v = Vector2::new(v.x * decay[0], v.y * decay[1]);
            if p.y.abs() > self.bound[1] {
                p.y = p.y.signum() * (2.0 * self.bound[1] - p.y.abs());
                v.y *= -self.restitution;
            }
            if p.x.abs() > self.bound[0] {
                if p.y.abs() >= self.goal_half {
                    // The end rim's face beside the goal.
                    p.x = p.x.signum() * (2.0 * self.bound[0] - p.x.abs());
                    v.x *= -self.restitution;
                } else if p.x.abs() > self.bound[0] + self.radius {
                    // Through the mouth, past the rim's inner face: out of the table.
                    out.push(PuckState {
                        t: k as f64 * dt,
                        p,
                        v,
                    });
                    break;
                } else {
                    // Inside the mouth's opening, the goal post's edge may be touched: the rim
                    // pieces end in sharp corners, and a puck meeting one bounces off along the
                    // line from the corner to its centre.
                    let corner = Vector2::new(
                        p.x.signum() * (self.bound[0] + self.radius),
                        p.y.signum() * self.goal_half,
                    );
                    let off = p - corner;
                    if off.norm() < self.radius && v.dot(&off) < 0.0 {
                        // Back to the instant of contact within the step, reflect there, and
                        // go on for the rest of the step: the corner's normal turns fast.
                        let p0 = p - v * dt;
                        let d0 = p0 - corner;
                        let (a, b, c) = (
                            v.norm_squared(),
                            2.0 * d0.dot(&v),
                            d0.norm_squared() - self.radius * self.radius,
                        );
                        let disc = (b * b - 4.0 * a * c).max(0.0);
                        let tau = ((-b - disc.sqrt()) / (2.0 * a)).clamp(0.0, dt);
                        let at = p0 + v * tau;
                        let n = (at - corner).normalize();
                        let vn = v.dot(&n);
                        v -= n * ((1.0 + self.restitution) * vn);
                        p = at + v * (dt - tau);
                    }
                }
            }
            out.push(PuckState {
                t: k as f64 * dt,
                p,
                v,
            });
        }
        out
    }
}
