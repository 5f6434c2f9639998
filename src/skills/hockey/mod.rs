//! Air-hockey leaves: `hit`, `defend`, `prepare`, `ready` and the conditions `puck_in_own_half`,
//! `puck_approaching`, `puck_heading_in`, `puck_slow`. Each plans a mallet path on the table
//! from the reference last commanded (so leaves hand over without a jump), re-plans from the
//! observed puck every tick, and commands the point of its path one control period ahead
//! through the scene's IK.
//!
//! | leaf | Success | Failure | Running |
//! | --- | --- | --- | --- |
//! | hit | the puck leaves the strike moving toward the opponent's end | the strike ended and the puck did not | approaching, striking |
//! | defend | the puck is slow (< 0.1 m/s) in the own half, not drifting into the own goal | the puck escaped into the opponent's half | waiting, catching |
//! | prepare | the pushed puck leaves the mallet | no push fits, or the push ended and the puck did not move | approaching, pushing |
//! | ready | the mallet is home and still | — | moving |
//! | puck_in_own_half | puck centre x < 0 | otherwise | — |
//! | puck_approaching | puck moving toward the own goal faster than `speed` | otherwise | — |
//! | puck_heading_in | the puck model sends the puck into the own goal within 5 s | otherwise | — |
//! | puck_slow | puck slower than `speed` | otherwise | — |

use std::sync::Arc;

use nalgebra::Vector2;

use crate::bt::{Context, KindSpec, Registry, RegistryError};
use crate::learn::PolicyScene;
use crate::task::{HockeyEnv, HockeyView, ObservedTable};

mod defend;
mod features;
mod hit;
mod path;
mod prepare;
mod ready;
mod reward;

pub use features::{HockeyFeature, HockeyLayout, observe_feature};

/// What a hockey leaf runs against: the robot's observed view (`task::HockeyView`) and the
/// engine's clock. The scripted leaves and conditions are written over it, so they cannot read
/// the truth, and any world that supplies the view runs them.
pub trait HockeyContext: HockeyView + Context + 'static {}

impl<T: HockeyView + Context + 'static> HockeyContext for T {}

// Where the scene meets its leaves: the engine reads only its clock.
impl Context for HockeyEnv {
    fn now_s(&self) -> f64 {
        self.now()
    }
}

// A table from outside: its clock counts the observations taken in.
impl Context for ObservedTable {
    fn now_s(&self) -> f64 {
        HockeyView::now(self)
    }
}

use defend::*;
use hit::*;
use path::*;
use prepare::*;
use ready::*;

type V2 = Vector2<f64>;

/// Registers the air-hockey leaves, scripted and learned, for a table `E` (arbor's own or one
/// from outside) whose arm has `layout` (the learned leaves' feature widths).
pub fn register_hockey<E: HockeyContext + PolicyScene<Layout = HockeyLayout>>(
    r: &mut Registry<E>,
    layout: &HockeyLayout,
) -> Result<(), RegistryError> {
    r.register(
        KindSpec::action("hit", "strikes the puck into the opponent's goal, banking off a side rim if the direct line has no room")
            .input_or::<f64>("speed", 1.2, "largest mallet speed at contact, m/s"),
        Arc::new(|a| {
            Ok(Box::new(Hit {
                speed: a.input("speed")?,
                path: Path::default(),
                track: Vec::new(),
                planned_t: 0.0,
                contact_t: 0.0,
                phase: HitPhase::Approach,
            }))
        }),
    )?;
    r.register(
        KindSpec::action(
            "defend",
            "meets the incoming puck on its predicted path and moves with it to take its speed out",
        )
        .input_or::<f64>("x_catch", -0.3, "the puck is met at or behind this x, m")
        .input_or::<bool>(
            "reactive",
            false,
            "plan every control period from the reference last commanded, and rejoin a kept plan from there (the DAgger expert: its action is a function of the state)",
        )
        .input_or::<bool>(
            "rebounds",
            true,
            "also catch the puck on its way back out after the end rim, to stop it in the own half (the defend task); false lets it go (a play: a catch that brakes an outgoing puck too hard sends it back at the own goal)",
        ),
        Arc::new(|a| {
            Ok(Box::new(Defend {
                expected: Vec::new(),
                x_catch: a.input("x_catch")?,
                reactive: a.input("reactive")?,
                rebounds: a.input("rebounds")?,
                path: Path::default(),
                contact: None,
                planned_from: (V2::zeros(), f64::NEG_INFINITY),
            }))
        }),
    )?;
    r.register(
        KindSpec::action(
            "prepare",
            "pushes a resting puck from where no strike fits (the own side rim, an own corner) to rest within a hit's width in the own half",
        ),
        Arc::new(|_| {
            Ok(Box::new(Prepare {
                path: Path::default(),
                planned_at: V2::zeros(),
                contact_t: 0.0,
                puck_speed: 0.0,
            }))
        }),
    )?;
    r.register(
        KindSpec::action(
            "ready",
            "returns the mallet to its home point (round the puck, never through it) and waits there",
        ),
        Arc::new(|_| {
            Ok(Box::new(Ready {
                path: Path::default(),
                waiting: false,
            }))
        }),
    )?;
    r.register(
        KindSpec::condition(
            "puck_in_own_half",
            "succeeds while a puck in play is in the robot's half",
        ),
        Arc::new(|_| Ok(Box::new(InOwnHalf))),
    )?;
    r.register(
        KindSpec::condition(
            "puck_approaching",
            "succeeds while the puck moves toward the robot's goal faster than `speed`",
        )
        .input_or::<f64>("speed", 0.1, "m/s"),
        Arc::new(|a| Ok(Box::new(Approaching(a.input("speed")?)))),
    )?;
    r.register(
        KindSpec::condition(
            "puck_heading_in",
            "succeeds while the puck model sends a puck in play into the robot's goal within 5 s (however slowly, after rims)",
        ),
        Arc::new(|_| Ok(Box::new(HeadingIn))),
    )?;
    r.register(
        KindSpec::condition(
            "puck_slow",
            "succeeds while the puck is slower than `speed`",
        )
        .input_or::<f64>("speed", 0.3, "m/s"),
        Arc::new(|a| Ok(Box::new(Slow(a.input("speed")?)))),
    )?;
    super::policy::register(r, false, layout)?;
    super::agent::register(r, layout)?;
    super::choose::register(r, layout)?;
    Ok(())
}

/// A registry with the built-in nodes and every air-hockey leaf, for the seed's planar arm.
pub fn hockey_registry() -> Registry<HockeyEnv> {
    hockey_registry_for(&HockeyLayout::default())
}

/// [`hockey_registry`] for arms of `layout`.
pub fn hockey_registry_for(layout: &HockeyLayout) -> Registry<HockeyEnv> {
    let mut r = Registry::new();
    register_hockey(&mut r, layout).expect("hockey leaves have distinct names");
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_meets_its_ends() {
        let s = Segment {
            t0: 1.0,
            t1: 1.5,
            p0: V2::new(0.0, 0.0),
            v0: V2::new(1.0, 0.0),
            p1: V2::new(0.3, 0.2),
            v1: V2::new(0.0, -1.0),
        };
        let (p, v) = s.sample(1.0);
        assert!((p - s.p0).norm() < 1e-12 && (v - s.v0).norm() < 1e-12);
        let (p, v) = s.sample(1.5);
        assert!((p - s.p1).norm() < 1e-12 && (v - s.v1).norm() < 1e-12);
    }

    /// One Hermite segment: t0, t1, p0, v0, p1, v1.
    type Spec = (f64, f64, [f64; 2], [f64; 2], [f64; 2], [f64; 2]);

    fn path_of(segments: &[Spec]) -> Path {
        let mut path = Path::default();
        let v2 = |a: [f64; 2]| V2::new(a[0], a[1]);
        for &(t0, t1, p0, v0, p1, v1) in segments {
            path.push(t0, t1, v2(p0), v2(v0), v2(p1), v2(v1));
        }
        path
    }

    /// `r` is `path` (position and velocity) at each of `times`.
    fn assert_on_path(r: &Path, path: &Path, times: impl IntoIterator<Item = f64>) {
        for t in times {
            let (a, b) = (path.sample(t).unwrap(), r.sample(t).unwrap());
            assert!(
                (a.0 - b.0).norm() < 1e-12 && (a.1 - b.1).norm() < 1e-12,
                "t {t}"
            );
        }
    }

    #[test]
    fn a_rejoin_from_a_point_of_the_path_is_the_path() {
        // Within one segment the cubic through two of its states is the segment itself, so an
        // expert rejoining its own plan follows that plan.
        let path = path_of(&[
            (1.0, 1.3, [0.0, 0.0], [0.0, 0.0], [0.2, 0.1], [1.0, 0.5]),
            (1.3, 1.5, [0.2, 0.1], [1.0, 0.5], [0.3, 0.1], [0.0, 0.0]),
        ]);
        let (p, v) = path.sample(1.05).unwrap();
        let r = rejoin(&path, 1.05, p, v);
        assert_on_path(&r, &path, (0..=50).map(|k| 1.05 + 0.01 * f64::from(k)));
    }

    #[test]
    fn a_rejoin_from_off_the_path_starts_there_and_joins_it_at_a_followable_acceleration() {
        let path = path_of(&[
            (1.0, 2.0, [0.0, 0.0], [0.0, 0.0], [0.5, 0.2], [0.4, 0.0]),
            (2.0, 2.3, [0.5, 0.2], [0.4, 0.0], [0.55, 0.2], [0.0, 0.0]),
        ]);
        let (p, v) = (V2::new(0.05, -0.05), V2::new(0.0, 0.3));
        let r = rejoin(&path, 1.1, p, v);
        let (q, u) = r.sample(1.1).unwrap();
        assert!((q - p).norm() < 1e-12 && (u - v).norm() < 1e-12);
        // Relative to the path it starts at ACCEL at most (by finite differences).
        let h = 1e-5;
        let rel = |t: f64| r.sample(t).unwrap().1 - path.sample(t).unwrap().1;
        let a0 = (rel(1.1 + h) - rel(1.1)) / h;
        assert!(
            a0.norm() <= ACCEL * 1.001,
            "starts at {} m/s² off the path",
            a0.norm()
        );
        let joined = r.segments[0].t1;
        assert!(
            joined > 1.1 + REJOIN_S,
            "a 7 cm offset is not removed in three periods"
        );
        assert!(joined < 2.0);
        assert_on_path(&r, &path, [joined, joined + 0.05, 2.0, 2.2, 2.5]);
    }
}
