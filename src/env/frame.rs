//! The frame layout shared with JavaScript: one flat `f32` record per drawn step.
//!
//! A frame is [`FRAME_HEADER`] followed by one [`ENTITY_FIELDS`] record per entity, entities in
//! the world's order ([`entity_kinds`]: chasers, target, obstacles). Its length depends on the
//! world's counts ([`frame_len`]); the page reads offsets from the schema its worker exports for
//! the run's config, never from literals.
//!
//! ```
//! use maddpg_e::frame::{entity_offset, frame_len, header_offset};
//! use maddpg_e::world::Team;
//! assert_eq!(header_offset("step"), Some(1));
//! assert_eq!(entity_offset(Team::default(), 3, "x"), Some(5 + 3 * 5));
//! assert_eq!(frame_len(Team::default()), 35);
//! assert_eq!(frame_len(Team { chasers: 5, ..Team::default() }), 45);
//! ```

use crate::env::scenario::{Scenario, StepOutcome};
use crate::env::world::Team;

/// Per-frame fields: the episode (from 1), the step within it (0 = the start), a bit mask of
/// the chasers that searched the target this step, one of the chasers in collision (fear), and
/// 1 when the step ended the episode by success.
pub const FRAME_HEADER: [&str; 5] = [
    "episode",
    "step",
    "searched_mask",
    "fear_mask",
    "terminated",
];

/// Per-entity fields.
pub const ENTITY_FIELDS: [&str; 5] = ["x", "y", "heading", "speed", "radius"];

/// What each entity record is, in order: `team.chasers` chasers, the target, the obstacles.
pub fn entity_kinds(team: Team) -> Vec<&'static str> {
    let mut kinds = vec!["chaser"; team.chasers];
    kinds.push("target");
    kinds.extend(std::iter::repeat_n("obstacle", team.obstacles));
    kinds
}

/// Floats per frame.
pub fn frame_len(team: Team) -> usize {
    FRAME_HEADER.len() + team.entities() * ENTITY_FIELDS.len()
}

/// Offset of a header field.
pub fn header_offset(name: &str) -> Option<usize> {
    FRAME_HEADER.iter().position(|&f| f == name)
}

/// Offset of field `name` of entity `e`.
pub fn entity_offset(team: Team, e: usize, name: &str) -> Option<usize> {
    let k = ENTITY_FIELDS.iter().position(|&f| f == name)?;
    (e < team.entities()).then(|| FRAME_HEADER.len() + e * ENTITY_FIELDS.len() + k)
}

/// Appends the current state as one frame; `out` is the step that led to it (None at a start).
pub fn push_frame(sc: &Scenario, episode: usize, out: Option<&StepOutcome>, buf: &mut Vec<f32>) {
    let w = &sc.world;
    let n = w.target_index();
    let mask = |bits: &[bool]| {
        bits[..n]
            .iter()
            .enumerate()
            .map(|(i, &b)| (b as u32) << i)
            .sum::<u32>() as f32
    };
    buf.push(episode as f32);
    buf.push(sc.t as f32);
    buf.push(out.map_or(0.0, |o| mask(&o.searched)));
    buf.push(out.map_or(0.0, |o| mask(&o.fear)));
    buf.push(out.map_or(0.0, |o| o.terminated as u8 as f32));
    for e in 0..w.counts().entities() {
        let p = w.position(e);
        let (heading, speed) = if e < w.movers.len() {
            (w.movers[e].heading, w.movers[e].speed)
        } else {
            (0.0, 0.0)
        };
        buf.extend_from_slice(&[p.x as f32, p.y as f32, heading as f32, speed as f32]);
        buf.push(w.radius(e) as f32);
    }
}
