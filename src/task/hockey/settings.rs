//! Two sections of the air-hockey scene file beside `config.rs`'s: `spatial:` (what an arm
//! moving in space holds) and `prepare:` (the prepare task's regions).

/// What an arm moving in space (the challenge's 7-DoF KUKA iiwa14) must hold that a planar arm
/// holds by construction: the mallet frame's height over the table (the IK holds it, the
/// challenge's end-effector constraint counts it) and frames kept above the table (the
/// challenge's link constraint). The mallet's disc then hangs vertically under the frame, as the
/// challenge's universal-joint plugin keeps it (a kinematic ball, `World::add_kinematic_ball`).
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spatial {
    /// The mallet frame (the universal joint's centre) over the table's surface, m. The
    /// challenge's 0.0645.
    pub height_m: f64,
    /// How far the measured frame may leave that height before the challenge counts an
    /// end-effector violation, m. The challenge's 0.02.
    #[serde(default = "Spatial::default_tolerance")]
    pub height_tolerance_m: f64,
    /// Frames of the robot kept above `link_height_m` (the challenge's elbow `link_4` and wrist
    /// `link_7`).
    #[serde(default)]
    pub links: Vec<String>,
    /// Their least height over the table's surface, m. The challenge's 0.25 in the robot frame,
    /// 0.15 over the table.
    #[serde(default)]
    pub link_height_m: f64,
}

impl Spatial {
    fn default_tolerance() -> f64 {
        0.02
    }
}

/// The prepare task's start regions and goal (the challenge's env_prepare.py).
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PrepareTask {
    /// The side region: x range and |y| range, m. Default [−0.8, −0.2] and [0.39105, 0.48535].
    pub side_x: [f64; 2],
    /// |y| range of the side region, m.
    pub side_y: [f64; 2],
    /// The corner region: x range, m. Default [−0.94, −0.8].
    pub corner_x: [f64; 2],
    /// |y| range of the corner region, m. Default [0.125, 0.48535].
    pub corner_y: [f64; 2],
    /// Success: the puck slow (x velocity below 0.1 m/s) with x in this range... Default
    /// (−0.8, −0.2].
    pub goal_x: [f64; 2],
    /// ...and |y| below this, m. Default 0.39105.
    pub goal_y: f64,
}

impl Default for PrepareTask {
    fn default() -> Self {
        PrepareTask {
            side_x: [-0.8, -0.2],
            side_y: [0.39105, 0.48535],
            corner_x: [-0.94, -0.8],
            corner_y: [0.125, 0.48535],
            goal_x: [-0.8, -0.2],
            goal_y: 0.39105,
        }
    }
}
