//! The geometry an arm scene's tests share, over values only: the observed view (`view.rs`)
//! feeds them what the robot observes, the true view (`truth.rs`) what is, so a leaf's
//! `on_top` and the referee's are the same test on different evidence.

use nalgebra::{Isometry3, Vector3};

use super::Region;

/// How far past an object's width the pads may stand and still touch it, m: each pad within
/// the 1 mm the true view counts as touching.
const GAP_OVER_M: f64 = 0.002;
/// The step at which the fingers are sampled along their length, m.
const ALONG_FINGERS_STEP_M: f64 = 0.01;
/// Observed positions are trusted to this many of the sensor's standard deviations along the
/// closing axis, where a held object may sit up to half the gap off the grip point: a 5 σ
/// excursion on one axis comes once in about 1.7 million draws, so a held object is not seen
/// to fall out of the hand by noise.
const SIGMAS: f64 = 5.0;
/// ... and across it, where the object's own half extents and the pads' reach already keep a
/// held object's centre 2–3 cm inside the bound: 3 σ more keeps it held and the cube below
/// an empty hand (a stack's lower cube, 5 cm under the grip point) out.
const SIGMAS_ACROSS: f64 = 3.0;

/// True if the centre `p` is inside the region `r`.
pub(crate) fn in_region(p: Option<Vector3<f64>>, r: Option<Region>) -> bool {
    match (p, r) {
        (Some(p), Some(r)) => {
            let d = p - r.centre;
            (0..3).all(|i| d[i].abs() <= r.half[i])
        }
        _ => false,
    }
}

/// True if the centre `p` of an object of half extents `half` is at least `height` above where
/// it would rest on a table at `table_z`.
pub(crate) fn lifted(
    p: Option<Vector3<f64>>,
    half: Option<[f64; 3]>,
    table_z: f64,
    height: f64,
) -> bool {
    match (p, half) {
        (Some(p), Some(h)) => p.z > table_z + h[2] + height,
        _ => false,
    }
}

/// True if the pose's z axis is within `tolerance_rad` of the vertical.
pub(crate) fn upright(pose: Option<Isometry3<f64>>, tolerance_rad: f64) -> bool {
    pose.is_some_and(|p| {
        let z = p.rotation * Vector3::z();
        z.z.clamp(-1.0, 1.0).acos() <= tolerance_rad
    })
}

/// How far apart two objects may be and touch, m: the 1 mm the true view counts as touching,
/// and 3 σ of the sensor's noise on each of the two positions.
pub(crate) fn touching_within(noise_m: f64) -> f64 {
    1e-3 + 2.0 * 3.0 * noise_m
}

/// The distance between two boxes of half extents `ha`, `hb` at poses `pa`, `pb`, m (0 when
/// they overlap): the separating-axis bound, exact for boxes whose faces are parallel (a
/// stack, cubes side by side) and a lower bound otherwise.
pub(crate) fn boxes_apart(
    pa: &Isometry3<f64>,
    ha: &[f64; 3],
    pb: &Isometry3<f64>,
    hb: &[f64; 3],
) -> f64 {
    let d = pb.translation.vector - pa.translation.vector;
    let axes_a: Vec<Vector3<f64>> = (0..3).map(|i| pa.rotation * Vector3::ith(i, 1.0)).collect();
    let axes_b: Vec<Vector3<f64>> = (0..3).map(|i| pb.rotation * Vector3::ith(i, 1.0)).collect();
    let reach = |axis: &Vector3<f64>, axes: &[Vector3<f64>], h: &[f64; 3]| -> f64 {
        (0..3).map(|i| h[i] * axes[i].dot(axis).abs()).sum()
    };
    axes_a
        .iter()
        .chain(&axes_b)
        .map(|n| d.dot(n).abs() - reach(n, &axes_a, ha) - reach(n, &axes_b, hb))
        .fold(0.0, f64::max)
}

/// How far off the stacked height a stack's upper object may be, m.
const STACKED_M: f64 = 0.005;
/// How far above the stacked height an object may be seen and still rest on the one below, m:
/// the 1 mm the true view counts as touching.
const RESTING_M: f64 = 0.001;

/// True if object `a` (centre `pa`, half extents `ha`) sits on `b` as a stack does: centred
/// over `b`'s top face, at the stacked height within 5 mm, and no more than `above` m over it
/// (the true view asks for contact instead; the observed view gives 1 mm plus what the noise
/// allows, so a cube held 3 mm above its place is not yet on it).
pub(crate) fn stacked(
    pa: Option<Vector3<f64>>,
    pb: Option<Vector3<f64>>,
    ha: Option<[f64; 3]>,
    hb: Option<[f64; 3]>,
    above: f64,
) -> bool {
    let (Some(pa), Some(pb), Some(ha), Some(hb)) = (pa, pb, ha, hb) else {
        return false;
    };
    let dz = pa.z - pb.z - (ha[2] + hb[2]);
    let dxy = ((pa.x - pb.x).powi(2) + (pa.y - pb.y).powi(2)).sqrt();
    dz.abs() < STACKED_M && dz < above && dxy < hb[0]
}

/// The `above` of [`stacked`] for two positions observed with noise `noise_m` each.
pub(crate) fn resting_above(noise_m: f64) -> f64 {
    RESTING_M + SIGMAS * std::f64::consts::SQRT_2 * noise_m
}

/// Half the extent of a box of half extents `half`, turned by `pose`, along the unit `axis`.
fn half_width(pose: &Isometry3<f64>, half: &[f64; 3], axis: &Vector3<f64>) -> f64 {
    let r = pose.rotation.to_rotation_matrix();
    (0..3)
        .map(|i| r.matrix().column(i).dot(axis).abs() * half[i])
        .sum()
}

/// The camera's noise, standard deviations: of a position (m, per axis) and of an orientation
/// (rad, about each axis).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Noise {
    pub(crate) m: f64,
    pub(crate) rad: f64,
}

/// Where the line `o + t·a` (tool frame) enters and leaves a box of half extents `half` at
/// pose `local`: the slab method. `None` if it misses the box.
fn chord(
    local: &Isometry3<f64>,
    half: &[f64; 3],
    o: &Vector3<f64>,
    a: &Vector3<f64>,
) -> Option<(f64, f64)> {
    let inv = local.rotation.inverse();
    let (o, a) = (inv * (o - local.translation.vector), inv * a);
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..3 {
        if a[i].abs() < 1e-12 {
            if o[i].abs() > half[i] {
                return None;
            }
        } else {
            let (p, q) = ((-half[i] - o[i]) / a[i], (half[i] - o[i]) / a[i]);
            t0 = t0.max(p.min(q));
            t1 = t1.min(p.max(q));
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// True if an object held between the pads would be seen so: its pose `local` in the tool
/// frame, its half extents `half`, the closing axis `axis` (tool frame), the pads at `pads`
/// along it from the grip point (each finger closes on its own until it meets the object, so
/// an object gripped off the grip point has the pads off it too), `pad_half` the pads'
/// half width across the axis and `fingers_z` how far the fingers reach along the tool's z
/// (from the wrist's side to the tips'). Each pad is at the object's face on its side, or pressed into
/// it, somewhere on the pad (the object is sampled along lines across the pads: a turned cube
/// is narrower at the pads than its full width); its centre is between them; and they are not
/// closer than half its smallest side. Poses observed with `noise` are trusted to [`SIGMAS`].
pub(crate) fn between_pads(
    local: &Isometry3<f64>,
    half: &[f64; 3],
    axis: &Vector3<f64>,
    pads: [f64; 2],
    pad_half: f64,
    fingers_z: [f64; 2],
    noise: Noise,
) -> bool {
    let axis = axis.normalize();
    let (lo, hi) = (pads[0].min(pads[1]), pads[0].max(pads[1]));
    let c = local.translation.vector;
    // Nothing further from the grip point than its own half diagonal beyond the hand's reach
    // can be between the pads (a clutter of cubes costs a distance each, not a sampling).
    let hand = lo.abs().max(hi.abs()) + fingers_z[0].abs().max(fingers_z[1].abs()) + pad_half;
    let diagonal = Vector3::from(*half).norm();
    if c.norm() > diagonal + hand + SIGMAS * noise.m * 3f64.sqrt() + GAP_OVER_M {
        return false;
    }
    let along = c.dot(&axis);
    let slack = SIGMAS * noise.m;
    if along <= lo - slack || along >= hi + slack {
        return false;
    }
    // A turned or tilted object is pinched where it is narrower than its full width (across
    // an edge, nearer a corner), but pads closer than half its smallest side have let it go.
    let smallest = 2.0 * half.iter().copied().fold(f64::INFINITY, f64::min);
    if hi - lo < smallest / 2.0 {
        return false;
    }
    // Each direction cosine of a turned box moves at most by the turn's angle, so under
    // orientation noise its faces by at most that times the sum of its half extents.
    let turned = SIGMAS * noise.rad * half.iter().sum::<f64>();
    // Where the pads stand against the object's faces is as sure as the camera; how far apart
    // they stand against its width there is as sure as the encoders (and its orientation).
    let reach = GAP_OVER_M / 2.0 + slack + turned;
    let fits = |t0: f64, t1: f64| hi - lo <= t1 - t0 + GAP_OVER_M + 2.0 * turned;
    // Across the closing axis and the tool's z (along the fingers), in the tool frame.
    let u = axis
        .cross(&Vector3::z())
        .try_normalize(1e-9)
        .unwrap_or_else(Vector3::x);
    let across = SIGMAS_ACROSS * noise.m;
    // The object's full width across the axis stands for where the pads meet it too: the
    // lines sample the pads, not every edge a tilted object presents to them.
    let w = half_width(local, half, &axis);
    let z_half = half_width(local, half, &Vector3::z());
    let on_fingers = c.z + z_half >= fingers_z[0] - across
        && c.z - z_half <= fingers_z[1] + across
        && c.dot(&u).abs() <= half_width(local, half, &u) + pad_half + across;
    let (mut lo_on, mut hi_on) = if on_fingers && fits(along - w, along + w) {
        (lo >= along - w - reach, hi <= along + w + reach)
    } else {
        (false, false)
    };
    let [z0, z1] = fingers_z;
    let steps = ((z1 - z0) / ALONG_FINGERS_STEP_M).ceil().max(1.0) as i32;
    for su in [-1.0, 0.0, 1.0] {
        for k in 0..=steps {
            let z = z0 + (z1 - z0) * f64::from(k) / f64::from(steps);
            let o = u * (su * (pad_half + across)) + Vector3::z() * z;
            if let Some((t0, t1)) = chord(local, half, &o, &axis)
                && fits(t0, t1)
            {
                lo_on |= lo >= t0 - reach;
                hi_on |= hi <= t1 + reach;
            }
        }
    }
    lo_on && hi_on
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    const CUBE: [f64; 3] = [0.02; 3];
    const EXACT: Noise = Noise { m: 0.0, rad: 0.0 };
    /// Sawyer's pads: 5 mm either side of the closing axis.
    const PAD: f64 = 0.005;
    /// Sawyer's fingers: from 6.2 cm on the wrist's side of the grip point to 1.3 cm past it.
    const FINGERS: [f64; 2] = [-0.062, 0.013];

    /// Pads `gap` apart, centred on the grip point.
    fn sym(gap: f64) -> [f64; 2] {
        [-gap / 2.0, gap / 2.0]
    }

    fn at(x: f64, y: f64, z: f64, yaw: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Vector3::new(x, y, z).into(),
            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
        )
    }

    /// A 4 cm cube squarely between pads closing along y: held with the pads at its width or
    /// pressed a little in; not with them open, closed on nothing, or with it beside the hand.
    #[test]
    fn a_cube_is_held_only_between_pads_closed_to_its_width() {
        let y = Vector3::y();
        let centred = at(0.0, 0.0, 0.0, 0.0);
        assert!(between_pads(
            &centred,
            &CUBE,
            &y,
            sym(0.0405),
            PAD,
            FINGERS,
            EXACT
        ));
        assert!(between_pads(
            &centred,
            &CUBE,
            &y,
            sym(0.038),
            PAD,
            FINGERS,
            EXACT
        ));
        assert!(
            !between_pads(&centred, &CUBE, &y, sym(0.0596), PAD, FINGERS, EXACT),
            "open"
        );
        assert!(
            between_pads(&centred, &CUBE, &y, sym(0.036), PAD, FINGERS, EXACT),
            "pressed in"
        );
        assert!(
            !between_pads(&centred, &CUBE, &y, sym(0.0136), PAD, FINGERS, EXACT),
            "closed on nothing"
        );
        assert!(
            !between_pads(
                &at(0.0, 0.0, 0.045, 0.0),
                &CUBE,
                &y,
                sym(0.040),
                PAD,
                FINGERS,
                EXACT
            ),
            "beyond the fingertips"
        );
        let off = at(0.0, 0.01, 0.0, 0.0);
        assert!(
            between_pads(&off, &CUBE, &y, [-0.0105, 0.0295], PAD, FINGERS, EXACT),
            "gripped off centre, the pads on its faces"
        );
        assert!(
            !between_pads(&off, &CUBE, &y, sym(0.040), PAD, FINGERS, EXACT),
            "off centre, one pad off it"
        );
        assert!(
            !between_pads(
                &at(0.0, 0.025, 0.0, 0.0),
                &CUBE,
                &y,
                sym(0.040),
                PAD,
                FINGERS,
                EXACT
            ),
            "beside a pad"
        );
    }

    /// Turned 45° about the vertical the cube is 4√2 cm across its corners: pads 5.65 cm apart
    /// on the corner line hold it, 6 cm apart are off it; 4 cm beside the pads it is off them.
    #[test]
    fn pads_meet_a_turned_cube_where_it_is_under_them() {
        let turned = at(0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_4);
        let y = Vector3::y();
        assert!(between_pads(
            &turned,
            &CUBE,
            &y,
            sym(0.0565),
            PAD,
            FINGERS,
            EXACT
        ));
        assert!(!between_pads(
            &turned,
            &CUBE,
            &y,
            sym(0.060),
            PAD,
            FINGERS,
            EXACT
        ));
        let beside = at(0.04, 0.0, 0.0, std::f64::consts::FRAC_PI_4);
        assert!(!between_pads(
            &beside,
            &CUBE,
            &y,
            sym(0.0565),
            PAD,
            FINGERS,
            EXACT
        ));
        assert!(
            between_pads(&beside, &CUBE, &y, sym(0.0565), 0.02, FINGERS, EXACT),
            "wide pads"
        );
        assert!(!between_pads(
            &at(0.0, 0.0, 0.0, 0.0),
            &CUBE,
            &y,
            sym(0.0425),
            PAD,
            FINGERS,
            EXACT
        ));
    }

    /// Under a noisy camera a held cube seen 1 cm off where the pads hold it is still held
    /// (5 σ of 5 mm); under an exact one it is not.
    #[test]
    fn noise_widens_only_the_position_tests() {
        let off = at(0.0, 0.01, 0.0, 0.0);
        let y = Vector3::y();
        assert!(between_pads(
            &off,
            &CUBE,
            &y,
            sym(0.040),
            PAD,
            FINGERS,
            Noise { m: 0.005, rad: 0.0 }
        ));
        assert!(!between_pads(
            &off,
            &CUBE,
            &y,
            sym(0.040),
            PAD,
            FINGERS,
            EXACT
        ));
        assert!(
            !between_pads(
                &off,
                &CUBE,
                &y,
                sym(0.0596),
                PAD,
                FINGERS,
                Noise { m: 0.005, rad: 0.0 }
            ),
            "the gap is exact"
        );
    }

    /// A cube seen 3 mm over its place is not yet on it; at 0.5 mm it is; 4 mm in is still on
    /// it (soft contacts), off its top face it is not.
    #[test]
    fn boxes_are_apart_by_the_gap_between_their_faces() {
        let h = [0.02; 3];
        // Side by side, 1 cm between faces; stacked, touching; one inside the other.
        let d = boxes_apart(&at(0.0, 0.0, 0.0, 0.0), &h, &at(0.05, 0.0, 0.0, 0.0), &h);
        assert!((d - 0.01).abs() < 1e-12, "{d}");
        let d = boxes_apart(&at(0.0, 0.0, 0.0, 0.0), &h, &at(0.0, 0.0, 0.04, 0.3), &h);
        assert!(d.abs() < 1e-12, "{d}");
        assert_eq!(
            boxes_apart(&at(0.0, 0.0, 0.0, 0.0), &h, &at(0.01, 0.0, 0.0, 0.0), &h),
            0.0
        );
        // Turned 45° about z, the corner reaches 2√2 cm toward the other's face 5 cm away.
        let d = boxes_apart(
            &at(0.0, 0.0, 0.0, 0.0),
            &h,
            &at(0.05, 0.0, 0.0, std::f64::consts::FRAC_PI_4),
            &h,
        );
        assert!(
            (d - (0.05 - 0.02 - 0.02 * 2f64.sqrt())).abs() < 1e-12,
            "{d}"
        );
    }

    #[test]
    fn a_cube_rests_on_another_only_at_the_stacked_height() {
        let b = Some(Vector3::new(0.0, 0.0, 0.825));
        let on = |z: f64, x: f64| {
            stacked(
                Some(Vector3::new(x, 0.0, 0.825 + 0.045 + z)),
                b,
                Some(CUBE),
                Some([0.025; 3]),
                resting_above(0.0),
            )
        };
        assert!(!on(0.003, 0.0));
        assert!(on(0.0005, 0.0));
        assert!(on(-0.004, 0.0));
        assert!(!on(0.0, 0.03));
    }

    /// A square cube seen 0.2 rad turned under 0.2 rad of orientation noise may be held with
    /// the pads further apart than its face: its width is not trusted past what the noise
    /// allows.
    #[test]
    fn orientation_noise_widens_the_width_test() {
        let seen = at(0.0, 0.0, 0.0, 0.0);
        let y = Vector3::y();
        assert!(!between_pads(
            &seen,
            &CUBE,
            &y,
            sym(0.045),
            PAD,
            FINGERS,
            EXACT
        ));
        assert!(between_pads(
            &seen,
            &CUBE,
            &y,
            sym(0.045),
            PAD,
            FINGERS,
            Noise { m: 0.0, rad: 0.2 }
        ));
    }
}
