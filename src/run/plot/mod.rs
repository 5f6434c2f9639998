//! PNG plots of one episode, to look at what the controller did: the grip point against its
//! goal (x, y, z), the object heights, the finger gap, and a timeline of the leaf that ran with
//! the goal condition's truth beside it. Every line is named in a legend.
//! Text uses DejaVu Sans from the system if present (plots are drawn without labels otherwise).

use std::path::Path;

use plotters::prelude::*;

use crate::run::Episode;

mod arm;
mod hockey;

pub use arm::plot_episode;
pub use hockey::plot_hockey;

const FONTS: [&str; 2] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

/// Registers DejaVu Sans as `sans-serif` for plotters, once; false if the system has no copy.
pub fn register_font() -> bool {
    static ONCE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ONCE.get_or_init(|| {
        FONTS
            .iter()
            .find_map(|p| std::fs::read(p).ok())
            .is_some_and(|bytes| {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok()
            })
    })
}

pub(crate) type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

pub(super) type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;
pub(super) type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A legend key: a line `len` px long drawn in `style`.
pub(super) fn key(style: ShapeStyle, len: i32) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], style)
}

/// The chart's legend at `at`, when text can be drawn.
pub(super) fn legend<'a, 'b: 'a>(
    ch: &mut Chart<'a, 'b>,
    at: SeriesLabelPosition,
    text: bool,
) -> DrawResult<()> {
    if text {
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 14))
            .position(at)
            .draw()?;
    }
    Ok(())
}

/// A 1400 × 1000 white canvas split into 2 × 2 panels, drawn by `draw` (given the panels and
/// whether text can be drawn) and written as `dir/episode_<index>.png`.
pub(super) fn four_panels(
    dir: &Path,
    index: usize,
    draw: impl FnOnce(&[Area<'_>], bool) -> DrawResult<()>,
) -> DrawResult<std::path::PathBuf> {
    let text = register_font();
    let (w, h) = (1400u32, 1000u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((2, 2));
        draw(&panels, text)?;
        root.present()?;
    }
    write_png(&buf, w, h, dir, index)
}

/// A chart on one panel: margins, label areas (`y_label` px wide) and the caption when text
/// can be drawn, none of them otherwise.
pub(super) fn panel<'a, 'b>(
    area: &'a Area<'b>,
    caption: impl AsRef<str>,
    y_label: u32,
    text: bool,
) -> ChartBuilder<'a, 'b, BitMapBackend<'b>> {
    let mut c = ChartBuilder::on(area);
    c.margin(12)
        .x_label_area_size(if text { 30 } else { 0 })
        .y_label_area_size(if text { y_label } else { 0 });
    if text {
        c.caption(caption.as_ref(), ("sans-serif", 18));
    }
    c
}

/// A timeline of the leaf running at each control period, one row a leaf, each label on its
/// row; with `goal` (its text and its truth each period), a top row black where it holds.
pub(super) fn leaf_timeline<T, O>(
    area: &Area<'_>,
    e: &Episode<T, O>,
    t_s: &[f64],
    leaf_names: &[String],
    goal: Option<(&str, &[bool])>,
    text: bool,
) -> DrawResult<()> {
    let t_end = t_s.last().copied().unwrap_or(1.0).max(1e-3);
    let mut leaves: Vec<usize> = e.active_leaf.iter().flatten().copied().collect();
    leaves.sort_unstable();
    leaves.dedup();
    let paths: Vec<String> = leaves
        .iter()
        .map(|i| leaf_names.get(*i).cloned().unwrap_or_default())
        .collect();
    let mut names = row_labels(&paths, ROW_LABEL_CHARS);
    if goal.is_some() {
        names.push("goal holds".into());
    }
    let caption = match goal {
        Some((g, _)) => format!("leaf running; goal: {}", shorten(g, 70)),
        None => "leaf running".into(),
    };
    let mut c = panel(area, caption, 150, text);
    // Row r is centred on y = r, so its label (at the integer) sits on it.
    let rows = names.len().max(1);
    let mut ch = c.build_cartesian_2d(0.0..t_end, -0.5..(rows as f64 - 0.5))?;
    if text {
        ch.configure_mesh()
            .y_labels(2 * rows + 1)
            .y_label_formatter(&|y| {
                let r = y.round();
                if (y - r).abs() < 1e-6 && r >= 0.0 {
                    names.get(r as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .disable_y_mesh()
            .x_desc("t, s")
            .draw()?;
    }
    let dt = t_s.get(1).map_or(0.05, |t1| t1 - t_s[0]);
    let bar = |t: f64, row: usize| [(t, row as f64 - 0.35), (t + dt, row as f64 + 0.35)];
    for (k, leaf) in e.active_leaf.iter().enumerate() {
        if let Some(row) = leaf.and_then(|l| leaves.iter().position(|x| *x == l)) {
            let t = t_s.get(k).copied().unwrap_or(0.0);
            ch.draw_series(std::iter::once(Rectangle::new(
                bar(t, row),
                Palette99::pick(row).filled(),
            )))?;
        }
    }
    if let Some((_, holds)) = goal {
        let row = leaves.len();
        for (k, &h) in holds.iter().enumerate() {
            if h {
                let t = t_s.get(k).copied().unwrap_or(0.0);
                ch.draw_series(std::iter::once(Rectangle::new(bar(t, row), BLACK.filled())))?;
            }
        }
    }
    Ok(())
}

/// Characters a leaf's row label may take: what fits the timeline's 150 px label area at the
/// mesh font, so a label never spills into the panel beside it.
pub(super) const ROW_LABEL_CHARS: usize = 22;

/// One label a leaf path: its named parts (subtree names and the leaf, without the composites'
/// `sequence[2]` steps), as few trailing ones as tell its row from the others (`defend`,
/// `pick/prime`), the path's steps too only where names do not; cut from the front to `n`
/// characters if longer.
pub(super) fn row_labels(paths: &[String], n: usize) -> Vec<String> {
    let full: Vec<Vec<&str>> = paths.iter().map(|p| p.split('/').collect()).collect();
    let named: Vec<Vec<&str>> = full
        .iter()
        .map(|s| {
            let last = s.len().saturating_sub(1);
            (s.iter().enumerate())
                .filter(|(i, seg)| *i == last || !seg.contains('['))
                .map(|(_, seg)| *seg)
                .collect()
        })
        .collect();
    let tail = |s: &[&str], k: usize| s[s.len().saturating_sub(k)..].join("/");
    // Each row its own fewest trailing parts that no other row ends in.
    let shortest = |segments: &[Vec<&str>]| -> Option<Vec<String>> {
        let labels: Vec<String> = (segments.iter().enumerate())
            .map(|(i, s)| {
                let k = (1..s.len())
                    .find(|&k| {
                        let mine = tail(s, k);
                        (segments.iter().enumerate()).all(|(j, o)| j == i || tail(o, k) != mine)
                    })
                    .unwrap_or(s.len());
                tail(s, k)
            })
            .collect();
        let mut seen = labels.clone();
        seen.sort_unstable();
        seen.dedup();
        (seen.len() == labels.len()).then_some(labels)
    };
    let labels = shortest(&named)
        .or_else(|| shortest(&full))
        .unwrap_or_else(|| paths.to_vec());
    labels
        .into_iter()
        .map(|label| {
            let len = label.chars().count();
            if len <= n {
                label
            } else {
                format!("…{}", label.chars().skip(len + 1 - n).collect::<String>())
            }
        })
        .collect()
}

/// `s` cut to `n` characters with an ellipsis.
pub(super) fn shorten(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_owned()
    } else {
        format!("{}…", s.chars().take(n - 1).collect::<String>())
    }
}

/// Encodes an RGB buffer as `dir/episode_<index>.png`, written whole (temp file and rename).
pub(super) fn write_png(
    buf: &[u8],
    w: u32,
    h: u32,
    dir: &Path,
    index: usize,
) -> DrawResult<std::path::PathBuf> {
    let mut png_bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png_bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.write_header()?.write_image_data(buf)?;
    }
    std::fs::create_dir_all(dir)?;
    let path = dir.join(format!("episode_{index}.png"));
    crate::io::write_atomic(&path, &png_bytes)?;
    Ok(path)
}

/// A scene whose episodes can be plotted: the plot half of the scene contract.
pub trait PlotScene: crate::task::Scene {
    /// Draws the episode into `dir/episode_<i>.png`; `leaf_names` names each node.
    fn plot(
        e: &super::EpisodeOf<Self>,
        config: &Self::Config,
        leaf_names: &[String],
        dir: &Path,
    ) -> DrawResult<std::path::PathBuf>;
}

#[cfg(test)]
mod tests {
    use super::row_labels;

    fn owned(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn a_row_is_labelled_by_its_leaf_when_that_tells_the_rows_apart() {
        let paths = owned(&[
            "force_success/reactive_fallback[2]/ready",
            "reactive_fallback[1]/reactive_sequence[2]/hit",
            "reactive_fallback[0]/reactive_sequence[1]/defend",
        ]);
        assert_eq!(row_labels(&paths, 22), owned(&["ready", "hit", "defend"]));
    }

    #[test]
    fn leaves_of_one_kind_in_two_subtrees_are_told_apart_by_the_subtree() {
        let paths = owned(&[
            "pick/sequence[0]/prime",
            "pick/sequence[1]/descend",
            "place/sequence[0]/prime",
        ]);
        assert_eq!(
            row_labels(&paths, 22),
            owned(&["pick/prime", "descend", "place/prime"])
        );
    }

    #[test]
    fn two_leaves_parted_only_by_their_step_keep_it_and_fit_the_label_area() {
        let paths = owned(&[
            "sequence[0]/move_to",
            "sequence[3]/move_to",
            "a_very_long_subtree_name_indeed/pick",
        ]);
        let labels = row_labels(&paths, 12);
        assert_eq!(labels[0], "…[0]/move_to");
        assert_eq!(labels[1], "…[3]/move_to");
        assert!(labels.iter().all(|l| l.chars().count() <= 12));
    }
}
