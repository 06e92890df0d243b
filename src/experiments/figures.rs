//! The comparison's figures with plotters, each as SVG and PNG: the average reward per episode
//! with a band of one standard deviation over seeds (the paper's Figures 5 and 9), the average
//! score (Figures 7 and 11), mean and standard deviation bars (Figures 6 and 10), and H, E and C
//! per episode for MADDPG-E. Every curve is a per-block mean from the runs' [`Curve`]s.
//!
//! Text needs a TrueType font; plotters' `ab_glyph` backend takes it from a file: DejaVu Sans
//! (Debian's `fonts-dejavu-core`) or the file named by `MADDPG_E_FONT`.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::experiments::summary::{band, AlgoSummary, Band, Series};

const FONT_PATHS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
];

/// Registers the font once; the error says how to get one.
pub(crate) fn font() -> Result<()> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        let mut paths: Vec<PathBuf> = std::env::var_os("MADDPG_E_FONT")
            .map(PathBuf::from)
            .into_iter()
            .collect();
        paths.extend(FONT_PATHS.iter().map(PathBuf::from));
        let path = paths.iter().find(|p| p.exists()).ok_or_else(|| {
            "figures need a TrueType font: install Debian's fonts-dejavu-core or set MADDPG_E_FONT to a .ttf file".to_string()
        })?;
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
            .map_err(|_| format!("{} is not a TrueType font", path.display()))
    })
    .clone()
    .map_err(Error::Input)
}

/// The paper's colours (Figures 5-11: MADDPG-E green, MADDPG-ICM red, MADDPG blue), the page's;
/// the map's control arm (MADDPG, r_e twice) grey.
fn colour(algorithm: &str) -> RGBColor {
    match algorithm {
        "maddpg-e" => RGBColor(30, 142, 62),
        "maddpg-icm" => RGBColor(192, 57, 43),
        "maddpg-2re" => RGBColor(110, 110, 110),
        _ => RGBColor(31, 95, 191),
    }
}

pub(crate) fn plot_err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Input(format!("cannot draw a figure: {e:?}"))
}

/// A named, coloured band.
type Line = (String, RGBColor, Band);

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-6);
    (lo - pad, hi + pad)
}

/// A chart over episodes 0..`xmax` (x) and `y` on `area`, in the figures' one style, with its
/// mesh drawn.
fn episode_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    ylabel: &str,
    xmax: f64,
    y: (f64, f64),
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..xmax, y.0..y.1)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("episode")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc(ylabel)
        .draw()
        .map_err(plot_err)?;
    Ok(chart)
}

/// One named series: a filled band from `lo` to `hi` (opacity `alpha`) under a line at `mid`,
/// points `(x, mid, lo, hi)`, and its legend entry; non-finite values are left out.
fn band_series<DB: DrawingBackend, C: Color + Copy + 'static>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    name: String,
    c: C,
    alpha: f64,
    pts: &[(f64, f64, f64, f64)],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let poly: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| (p.0, p.3))
        .chain(pts.iter().rev().map(|p| (p.0, p.2)))
        .filter(|p| p.1.is_finite())
        .collect();
    chart
        .draw_series(std::iter::once(Polygon::new(poly, c.mix(alpha).filled())))
        .map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(
            pts.iter().filter(|p| p.1.is_finite()).map(|p| (p.0, p.1)),
            c.stroke_width(2),
        ))
        .map_err(plot_err)?
        .label(name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    Ok(())
}

/// Mean lines with a one-std band, one per algorithm.
fn lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    ylabel: &str,
    series: &[Line],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let xmax = series
        .iter()
        .flat_map(|s| s.2.iter().map(|p| p.0))
        .fold(1.0, f64::max);
    let (lo, hi) = range(
        series
            .iter()
            .flat_map(|s| s.2.iter().flat_map(|p| [p.1 - p.2, p.1 + p.2])),
    );
    let mut chart = episode_chart(root, title, ylabel, xmax, (lo, hi))?;
    for (name, c, pts) in series {
        let pts: Vec<_> = pts
            .iter()
            .map(|p| (p.0, p.1, p.1 - p.2, p.1 + p.2))
            .collect();
        band_series(&mut chart, name.clone(), *c, 0.2, &pts)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)?;
    Ok(())
}

/// Mean and std bars of one summary figure per algorithm.
fn bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    algos: &[AlgoSummary],
    figure: usize,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = range(algos.iter().flat_map(|a| {
        let (m, s) = a.figures[figure];
        [m - s, m + s, 0.0]
    }));
    let n = algos.len();
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((0..n).into_segmented(), lo..hi)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(k) => {
                algos.get(*k).map_or(String::new(), |a| a.algorithm.clone())
            }
            _ => String::new(),
        })
        .draw()
        .map_err(plot_err)?;
    for (k, a) in algos.iter().enumerate() {
        let (m, s) = a.figures[figure];
        if !m.is_finite() {
            continue;
        }
        let c = colour(&a.algorithm);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [
                    (SegmentValue::Exact(k), 0.0),
                    (SegmentValue::Exact(k + 1), m),
                ],
                c.mix(0.6).filled(),
            )))
            .map_err(plot_err)?;
        chart
            .draw_series(std::iter::once(ErrorBar::new_vertical(
                SegmentValue::CenterOf(k),
                m - s,
                m,
                m + s,
                BLACK.stroke_width(2),
                12,
            )))
            .map_err(plot_err)?;
    }
    Ok(())
}

/// Draws every figure into `dir` as `<name>.svg` (one format: results/ commits them); returns
/// the files written.
pub fn write_all(
    dir: &Path,
    series: &[Series],
    algos: &[AlgoSummary],
    experiment: &str,
) -> Result<Vec<PathBuf>> {
    font()?;
    let mut written = Vec::new();
    let curve_set = |col: &str| -> Vec<Line> {
        series
            .iter()
            .map(|s| {
                (
                    s.algorithm.to_string(),
                    colour(s.algorithm),
                    band(&s.curves, col),
                )
            })
            .collect()
    };
    let reward = curve_set("return_total");
    let score = curve_set("score");
    let emotion: Vec<(&str, Band)> = series
        .iter()
        .find(|s| s.algorithm == "maddpg-e")
        .map(|s| {
            ["H", "E", "C"]
                .iter()
                .map(|c| (*c, band(&s.curves, c)))
                .collect()
        })
        .unwrap_or_default();
    macro_rules! figure {
        ($name:expr, $size:expr, $draw:expr) => {{
            let svg = dir.join(format!("{}.svg", $name));
            {
                let root = SVGBackend::new(&svg, $size).into_drawing_area();
                root.fill(&WHITE).map_err(plot_err)?;
                $draw(&root)?;
                root.present().map_err(plot_err)?;
            }
            written.push(svg);
        }};
    }
    figure!("reward", (900, 500), |r| lines(
        r,
        &format!("Average reward per episode, {experiment} (mean ± 1 std over seeds)"),
        "return_total",
        &reward
    ));
    figure!("score", (900, 500), |r| lines(
        r,
        &format!("Average score per episode, {experiment}"),
        "score",
        &score
    ));
    figure!("bars", (900, 500), |r: &DrawingArea<_, Shift>| {
        let halves = r.split_evenly((1, 2));
        bars(&halves[0], "Average reward (mean ± std)", algos, 0)?;
        bars(&halves[1], "Average score (mean ± std)", algos, 2)
    });
    if !emotion.is_empty() {
        figure!("emotion", (900, 750), |r: &DrawingArea<_, Shift>| {
            let rows = r.split_evenly((3, 1));
            for (area, (name, pts)) in rows.iter().zip(&emotion) {
                let s = vec![(format!("maddpg-e {name}"), colour("maddpg-e"), pts.clone())];
                lines(
                    area,
                    &format!("MADDPG-E: {name} per episode (block means)"),
                    name,
                    &s,
                )?;
            }
            Ok::<(), Error>(())
        });
    }
    Ok(written)
}

/// `emotion-blocks.svg` (issue 30): per MADDPG-E run, eq. 14's C per 1,000 episodes (median, a
/// band from the 5th to the 95th percentile) above, the fraction of episodes with E = 1 below.
pub fn emotion_blocks(
    dir: &Path,
    runs: &crate::experiments::emotion_blocks::RunBlocks,
    title: &str,
) -> Result<PathBuf> {
    font()?;
    let svg = dir.join("emotion-blocks.svg");
    {
        let root = SVGBackend::new(&svg, (900, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let rows = root.split_evenly((2, 1));
        let xmax = runs
            .iter()
            .flat_map(|r| r.2.iter().map(|b| (b.first_episode + b.episodes) as f64))
            .fold(1.0, f64::max);
        let all = || runs.iter().flat_map(|r| r.2.iter());
        let (lo, hi) = range(all().flat_map(|b| [b.c_p05, b.c_p95]));
        let palette = |k: usize| Palette99::pick(k).to_rgba();
        // A block's point: its middle episode.
        let mid = |b: &crate::experiments::emotion_blocks::Block| {
            b.first_episode as f64 + b.episodes as f64 / 2.0
        };
        let title = format!("{title}: C per 1,000 episodes (median, 5-95 %)");
        let mut chart = episode_chart(&rows[0], &title, "C", xmax, (lo, hi))?;
        for (k, (_, seed, bs)) in runs.iter().enumerate() {
            let pts: Vec<_> = bs
                .iter()
                .map(|b| (mid(b), b.c_median, b.c_p05, b.c_p95))
                .collect();
            band_series(&mut chart, format!("seed {seed}"), palette(k), 0.12, &pts)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
        let caption = "fraction of episodes with E = 1";
        let mut chart = episode_chart(&rows[1], caption, "E = 1", xmax, (0.0, 1.0))?;
        for (k, (_, _, bs)) in runs.iter().enumerate() {
            chart
                .draw_series(LineSeries::new(
                    bs.iter().map(|b| (mid(b), b.e_fraction)),
                    palette(k).stroke_width(2),
                ))
                .map_err(plot_err)?;
        }
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}
