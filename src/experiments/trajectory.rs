//! One greedy episode drawn as the paper's Figures 4 and 8 draw theirs: the arena, the two
//! obstacles, and each chaser's and the target's path from its start (a ring) to where it stood
//! when the episode ended (a disc of its radius), from the frames of [`crate::env::evaluate`]
//! (`maddpg-e eval --figure`), and the same steps as a table (`FIGURE.csv`: every mover's
//! position, heading and speed, each chaser's distance to the target, the masks) to read how
//! a chaser came in. Native only, like the other figures.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figures::{font, plot_err};
use crate::env::frame::{entity_kinds, entity_offset, frame_len, header_offset, FRAME_HEADER};
use crate::env::world::Team;
use crate::error::{Error, Result};

/// Chasers in three colours that are not the algorithms' (the figure shows one team).
const CHASERS: [RGBColor; 3] = [
    RGBColor(31, 95, 191),
    RGBColor(230, 126, 34),
    RGBColor(142, 68, 173),
];
const TARGET: RGBColor = RGBColor(192, 57, 43);

/// A circle of radius `r` around `(x, y)` in data coordinates, as a polygon.
fn disc(x: f64, y: f64, r: f64) -> Vec<(f64, f64)> {
    (0..48)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 48.0;
            (x + r * a.cos(), y + r * a.sin())
        })
        .collect()
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    frames: &[f32],
    team: Team,
    half: f64,
    title: &str,
) -> Result<()> {
    let len = frame_len(team);
    let n = frames.len() / len;
    let at = |f: usize, k: usize| frames[f * len + k] as f64;
    let field = |e: usize, name: &str| entity_offset(team, e, name).expect("a frame field");
    let last = n - 1;
    let steps = at(last, header_offset("step").expect("a header field")) as usize;
    let caught = at(last, header_offset("terminated").expect("a header field")) > 0.5;
    // The paper's verb: under either criterion (`touch` or eq. 15's `contain`) the chasers have
    // "searched" the target; "contained" was wrong for `touch` runs.
    let outcome = match caught {
        true => format!("target searched at step {steps}"),
        false => format!("not searched in {steps} steps"),
    };
    let mut chart = ChartBuilder::on(root)
        .caption(format!("{title}: {outcome}"), ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(-half..half, -half..half)
        .map_err(plot_err)?;
    chart.configure_mesh().draw().map_err(plot_err)?;
    for (e, kind) in entity_kinds(team).iter().enumerate() {
        let (x, y, r) = (field(e, "x"), field(e, "y"), field(e, "radius"));
        let colour = match (*kind, e) {
            ("chaser", i) => CHASERS[i % CHASERS.len()],
            ("target", _) => TARGET,
            _ => RGBColor(120, 120, 120),
        };
        if *kind == "obstacle" {
            let shape = disc(at(0, x), at(0, y), at(0, r));
            chart
                .draw_series(std::iter::once(Polygon::new(
                    shape,
                    colour.mix(0.5).filled(),
                )))
                .map_err(plot_err)?;
            continue;
        }
        let path: Vec<(f64, f64)> = (0..n).map(|f| (at(f, x), at(f, y))).collect();
        let label = match *kind {
            "chaser" => format!("chaser {}", e + 1),
            _ => "target".to_string(),
        };
        chart
            .draw_series(LineSeries::new(path, colour.stroke_width(2)))
            .map_err(plot_err)?
            .label(label)
            .legend(move |(px, py)| PathElement::new([(px, py), (px + 20, py)], colour));
        let start = disc(at(0, x), at(0, y), at(0, r));
        let mut ring = start.clone();
        ring.push(start[0]);
        chart
            .draw_series(std::iter::once(PathElement::new(
                ring,
                colour.stroke_width(2),
            )))
            .map_err(plot_err)?;
        let end = disc(at(last, x), at(last, y), at(last, r));
        chart
            .draw_series(std::iter::once(Polygon::new(end, colour.mix(0.8).filled())))
            .map_err(plot_err)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(plot_err)?;
    Ok(())
}

/// Writes `base.svg` of the episode in `frames` (one episode's frames, start
/// included, as [`crate::env::evaluate::Evaluation::frames`] holds them, of a world of `team`);
/// returns the files.
pub fn write(
    frames: &[f32],
    team: Team,
    arena_half: f64,
    title: &str,
    base: &Path,
) -> Result<Vec<PathBuf>> {
    let len = frame_len(team);
    if frames.len() < len || !frames.len().is_multiple_of(len) {
        return Err(Error::Input(format!(
            "a trajectory needs whole frames of {len} floats, got {}",
            frames.len()
        )));
    }
    font()?;
    let svg = base.with_extension("svg");
    {
        let root = SVGBackend::new(&svg, (640, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        draw(&root, frames, team, arena_half, title)?;
        root.present().map_err(plot_err)?;
    }
    let csv = base.with_extension("csv");
    std::fs::write(&csv, steps_csv(frames, team))
        .map_err(|e| Error::Input(format!("cannot write {}: {e}", csv.display())))?;
    Ok(vec![svg, csv])
}

/// The frames as CSV, one row per step: the frame's header but the episode (step,
/// searched_mask, fear_mask, terminated), then per
/// mover (`chaser1`.., `target`) x, y, heading and speed, and per chaser `dist_i` to the target.
pub fn steps_csv(frames: &[f32], team: Team) -> String {
    // A mover's columns, from the frame's entity fields (its radius never changes).
    const MOVER: [&str; 4] = ["x", "y", "heading", "speed"];
    let len = frame_len(team);
    let (movers, target) = (team.chasers + 1, team.chasers);
    let name = |e: usize| match e < team.chasers {
        true => format!("chaser{}", e + 1),
        false => "target".to_string(),
    };
    // The frame's header fields but the episode (one episode per trajectory).
    let head_fields = &FRAME_HEADER[1..];
    let mut out = head_fields.join(",");
    for e in 0..movers {
        for f in MOVER {
            out += &format!(",{}_{f}", name(e));
        }
    }
    for i in 0..team.chasers {
        out += &format!(",dist_{}", i + 1);
    }
    out.push('\n');
    let at = |fr: &[f32], e: usize, f: &str| fr[entity_offset(team, e, f).expect("a field")] as f64;
    for fr in frames.chunks_exact(len) {
        let head = |f: &str| fr[header_offset(f).expect("a header field")].to_string();
        out += &head_fields
            .iter()
            .map(|f| head(f))
            .collect::<Vec<_>>()
            .join(",");
        for e in 0..movers {
            for f in MOVER {
                out += &format!(",{:.5}", at(fr, e, f));
            }
        }
        for i in 0..team.chasers {
            let (dx, dy) = (
                at(fr, i, "x") - at(fr, target, "x"),
                at(fr, i, "y") - at(fr, target, "y"),
            );
            let d = dx.hypot(dy);
            out += &format!(",{d:.5}");
        }
        out.push('\n');
    }
    out
}
