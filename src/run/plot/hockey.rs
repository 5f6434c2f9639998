//! The air-hockey episode's plot: the puck and mallet on the table, their speeds, the serves'
//! outcomes and the leaf timeline.

use std::path::Path;

use plotters::prelude::*;

use super::{Area, DrawResult, PlotScene, four_panels, key, leaf_timeline, legend, panel};
use crate::run::Episode;
use crate::task::{HockeyConfig, HockeyTrace};

/// Draws an air-hockey episode into `dir/episode_<i>.png`: the puck's and the mallet's paths
/// on the table (with the commanded mallet reference), joint positions and velocities against
/// their limits (dashed: the challenge's 95 %), and the leaf timeline.
pub fn plot_hockey(
    e: &Episode<HockeyTrace, crate::task::HockeyOutcome>,
    config: &HockeyConfig,
    leaf_names: &[String],
    dir: &Path,
) -> DrawResult<std::path::PathBuf> {
    let tr = e.trace.as_ref().ok_or("the episode kept no trace")?;
    four_panels(dir, e.index, |panels, text| {
        table_panel(&panels[0], tr, config, text)?;
        for (k, (title, series, limits)) in [
            (
                "joint positions, rad (limits solid, 95 % dashed)",
                &tr.q,
                &tr.q_limit,
            ),
            (
                "joint velocities, rad/s (limits solid, 95 % dashed)",
                &tr.qd,
                &tr.qd_limit,
            ),
        ]
        .into_iter()
        .enumerate()
        {
            joint_panel(&panels[1 + k], title, series, limits, &tr.t_s, text)?;
        }
        leaf_timeline(&panels[3], e, &tr.t_s, leaf_names, None, text)?;
        Ok(())
    })
}

/// The table from above: rims, goals, the centre line, the puck's and mallet's paths and the
/// commanded reference.
fn table_panel(
    area: &Area<'_>,
    tr: &HockeyTrace,
    config: &HockeyConfig,
    text: bool,
) -> DrawResult<()> {
    let (lx, ly) = (config.table_size[0] / 2.0, config.table_size[1] / 2.0);
    let mut c = panel(
        area,
        "table: puck (blue), mallet (red), reference (pink)",
        40,
        text,
    );
    let mut ch = c.build_cartesian_2d(-(lx + 0.05)..(lx + 0.05), -(ly + 0.05)..(ly + 0.05))?;
    if text {
        ch.configure_mesh().x_desc("x, m").y_desc("y, m").draw()?;
    }
    let g = config.goal_width / 2.0;
    let outline = vec![(-lx, g), (-lx, ly), (lx, ly), (lx, g), (lx + 0.0, g)];
    ch.draw_series(LineSeries::new(outline, BLACK.stroke_width(3)))?;
    ch.draw_series(LineSeries::new(
        vec![(-lx, -g), (-lx, -ly), (lx, -ly), (lx, -g)],
        BLACK.stroke_width(3),
    ))?;
    ch.draw_series(LineSeries::new(vec![(0.0, -ly), (0.0, ly)], BLACK.mix(0.3)))?;
    for x in [-lx, lx] {
        ch.draw_series(LineSeries::new(
            vec![(x, -g), (x, g)],
            GREEN.stroke_width(5),
        ))?;
    }
    let pink = RGBColor(255, 150, 190);
    ch.draw_series(LineSeries::new(
        tr.mallet_ref.iter().map(|p| (p[0], p[1])),
        pink.stroke_width(1),
    ))?
    .label("mallet reference")
    .legend(key(pink.stroke_width(2), 20));
    ch.draw_series(LineSeries::new(
        tr.mallet.iter().map(|p| (p[0], p[1])),
        RED.stroke_width(2),
    ))?
    .label("mallet (dot: start)")
    .legend(key(RED.stroke_width(2), 20));
    ch.draw_series(LineSeries::new(
        tr.puck.iter().map(|p| (p[0], p[1])),
        BLUE.stroke_width(2),
    ))?
    .label("puck (dot: start)")
    .legend(key(BLUE.stroke_width(2), 20));
    legend(&mut ch, SeriesLabelPosition::LowerRight, text)?;
    if let (Some(p), Some(m)) = (tr.puck.first(), tr.mallet.first()) {
        ch.draw_series([
            Circle::new((p[0], p[1]), 5, BLUE.filled()),
            Circle::new((m[0], m[1]), 5, RED.filled()),
        ])?;
    }
    Ok(())
}

/// Each joint's position or velocity over time against its limits (solid) and the challenge's
/// 95 % (dashed). Three joints are drawn in their own units; more (the 7-DoF arm) as fractions of
/// their limits, so one scale shows them all.
fn joint_panel(
    area: &Area<'_>,
    title: &str,
    series: &[Vec<f64>],
    limits: &[f64],
    t_s: &[f64],
    text: bool,
) -> DrawResult<()> {
    let t_end = t_s.last().copied().unwrap_or(1.0).max(1e-3);
    let colors = [
        RED,
        GREEN,
        BLUE,
        CYAN,
        MAGENTA,
        RGBColor(230, 140, 0),
        BLACK,
    ];
    let n = limits.len();
    let scaled = n > 3;
    let unit = |i: usize| if scaled { 1.0 / limits[i] } else { 1.0 };
    let top = if scaled {
        1.05
    } else {
        limits.iter().copied().fold(0.0, f64::max) * 1.05
    };
    let title = if scaled {
        format!("{title}, as fractions of the limits")
    } else {
        title.to_string()
    };
    let mut c = panel(area, &title, 50, text);
    let mut ch = c.build_cartesian_2d(0.0..t_end, -top..top)?;
    if text {
        ch.configure_mesh().x_desc("t, s").draw()?;
    }
    for i in 0..n {
        let col = colors[i % colors.len()];
        let limit = limits[i] * unit(i);
        if !scaled || i == 0 {
            for sign in [-1.0, 1.0] {
                ch.draw_series(LineSeries::new(
                    vec![(0.0, sign * limit), (t_end, sign * limit)],
                    col.mix(0.5),
                ))?;
                ch.draw_series(DashedLineSeries::new(
                    vec![(0.0, sign * 0.95 * limit), (t_end, sign * 0.95 * limit)],
                    6,
                    4,
                    col.mix(0.5).into(),
                ))?;
            }
        }
        ch.draw_series(LineSeries::new(
            t_s.iter().copied().zip(
                series
                    .iter()
                    .map(|q| q.get(i).copied().unwrap_or(0.0) * unit(i)),
            ),
            col.stroke_width(2),
        ))?
        .label(format!("joint {}", i + 1))
        .legend(key(col.stroke_width(2), 20));
    }
    legend(&mut ch, SeriesLabelPosition::LowerRight, text)?;
    Ok(())
}

impl PlotScene for crate::task::HockeyEnv {
    fn plot(
        e: &Episode<HockeyTrace, crate::task::HockeyOutcome>,
        config: &HockeyConfig,
        leaf_names: &[String],
        dir: &Path,
    ) -> DrawResult<std::path::PathBuf> {
        plot_hockey(e, config, leaf_names, dir)
    }
}
