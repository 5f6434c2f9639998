//! The arm episode's plot: the grip point against its goal (x, y, z), the object heights, the
//! finger gap, and the leaf timeline with the goal condition's truth beside it.

use std::path::Path;

use plotters::prelude::*;

use super::{Area, DrawResult, PlotScene, four_panels, key, leaf_timeline, legend, panel};
use crate::run::Episode;
use crate::task::Trace;

/// Draws the episode into `dir/episode_<i>.png` (written whole: temp file and rename).
/// `leaf_names` gives each pre-order node index a short name.
pub fn plot_episode(
    e: &Episode,
    leaf_names: &[String],
    dir: &Path,
) -> DrawResult<std::path::PathBuf> {
    let tr = e.trace.as_ref().ok_or("the episode kept no trace")?;
    four_panels(dir, e.index, |panels, text| {
        let t_end = tr.t_s.last().copied().unwrap_or(1.0).max(0.1);
        grip_panel(&panels[0], tr, t_end, text)?;
        heights_panel(&panels[1], tr, t_end, text)?;
        gap_panel(&panels[2], tr, t_end, text)?;
        let goal = (!tr.goal_text.is_empty()).then(|| (tr.goal_text.as_str(), &tr.goal_holds[..]));
        leaf_timeline(&panels[3], e, &tr.t_s, leaf_names, goal, text)?;
        Ok(())
    })
}

/// The grip point against the OSC goal, x, y and z.
fn grip_panel(area: &Area<'_>, tr: &Trace, t_end: f64, text: bool) -> DrawResult<()> {
    let series = |i: usize, goal: bool| -> Vec<(f64, f64)> {
        tr.t_s
            .iter()
            .zip(if goal { &tr.goal } else { &tr.grip })
            .map(|(t, p)| (*t, p[i]))
            .collect()
    };
    let colors = [RED, GREEN, BLUE];
    let (lo, hi) = tr
        .grip
        .iter()
        .chain(&tr.goal)
        .flat_map(|p| p.iter().copied())
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    let mut c = panel(
        area,
        "grip point (solid) and OSC goal (dashed), m",
        50,
        text,
    );
    let mut ch = c.build_cartesian_2d(0.0..t_end, (lo - 0.02)..(hi + 0.02))?;
    if text {
        ch.configure_mesh().x_desc("t, s").draw()?;
    }
    for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
        let col = colors[i];
        ch.draw_series(LineSeries::new(series(i, false), col.stroke_width(2)))?
            .label(format!("grip point {axis}"))
            .legend(key(col.stroke_width(2), 20));
        ch.draw_series(DashedLineSeries::new(
            series(i, true),
            6,
            4,
            colors[i].mix(0.6).into(),
        ))?
        .label(format!("OSC goal {axis}"))
        .legend(key(col.mix(0.6).into(), 8));
    }
    legend(&mut ch, SeriesLabelPosition::MiddleRight, text)?;
    Ok(())
}

/// Each object's height.
fn heights_panel(area: &Area<'_>, tr: &Trace, t_end: f64, text: bool) -> DrawResult<()> {
    let mut c = panel(
        area,
        format!("object heights, m ({})", tr.names.join(", ")),
        50,
        text,
    );
    let (lo, hi) = tr
        .objects
        .iter()
        .flatten()
        .map(|p| p[2])
        .filter(|x| x.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    let mut ch = c.build_cartesian_2d(0.0..t_end, (lo - 0.01)..(hi + 0.01))?;
    if text {
        ch.configure_mesh().x_desc("t, s").draw()?;
    }
    for (k, ps) in tr.objects.iter().enumerate() {
        let col = if tr.names[k] == "cubeA" {
            RED
        } else if tr.names[k] == "cubeB" {
            GREEN
        } else {
            let (r, g, b) = Palette99::pick(k + 2).rgb();
            RGBColor(r, g, b)
        };
        ch.draw_series(LineSeries::new(
            tr.t_s.iter().copied().zip(ps.iter().map(|p| p[2])),
            col.stroke_width(2),
        ))?
        .label(tr.names[k].clone())
        .legend(key(col.stroke_width(2), 20));
    }
    legend(&mut ch, SeriesLabelPosition::UpperRight, text)?;
    Ok(())
}

/// The gap between the finger pads.
fn gap_panel(area: &Area<'_>, tr: &Trace, t_end: f64, text: bool) -> DrawResult<()> {
    let mut c = panel(area, "gap between the pads, m", 50, text);
    let top = tr.gap.iter().copied().fold(0.0_f64, f64::max).max(0.01) * 1.1;
    let mut ch = c.build_cartesian_2d(0.0..t_end, 0.0..top)?;
    if text {
        ch.configure_mesh().x_desc("t, s").draw()?;
    }
    ch.draw_series(LineSeries::new(
        tr.t_s.iter().copied().zip(tr.gap.iter().copied()),
        BLACK.stroke_width(2),
    ))?
    .label("gap between the finger pads")
    .legend(key(BLACK.stroke_width(2), 20));
    legend(&mut ch, SeriesLabelPosition::UpperRight, text)?;
    Ok(())
}

impl PlotScene for crate::task::ArmEnv {
    fn plot(
        e: &Episode,
        _config: &crate::task::ArmScene,
        leaf_names: &[String],
        dir: &Path,
    ) -> DrawResult<std::path::PathBuf> {
        plot_episode(e, leaf_names, dir)
    }
}
