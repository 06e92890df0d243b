//! The frame layout shared with JavaScript: one flat `f32` record per drawn step.
//!
//! A frame is [`FRAME_HEADER`] followed by one [`ENTITY_FIELDS`] record per entity, entities in
//! the world's order ([`ENTITY_KINDS`]: chasers, target, obstacles). The page reads offsets from
//! the exported schema, never from literals.
//!
//! ```
//! use maddpg_e::frame::{entity_offset, header_offset, FRAME_LEN};
//! assert_eq!(header_offset("step"), Some(1));
//! assert_eq!(entity_offset(3, "x"), Some(5 + 3 * 5));
//! assert_eq!(FRAME_LEN, 35);
//! ```

use crate::scenario::{Scenario, StepOutcome};
use crate::world::{N_CHASERS, N_ENTITIES, N_MOVERS};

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

/// What each entity record is, in order.
pub const ENTITY_KINDS: [&str; N_ENTITIES] = [
    "chaser", "chaser", "chaser", "target", "obstacle", "obstacle",
];

/// Floats per frame.
pub const FRAME_LEN: usize = FRAME_HEADER.len() + N_ENTITIES * ENTITY_FIELDS.len();

/// Offset of a header field.
pub fn header_offset(name: &str) -> Option<usize> {
    FRAME_HEADER.iter().position(|&f| f == name)
}

/// Offset of field `name` of entity `e`.
pub fn entity_offset(e: usize, name: &str) -> Option<usize> {
    let k = ENTITY_FIELDS.iter().position(|&f| f == name)?;
    (e < N_ENTITIES).then(|| FRAME_HEADER.len() + e * ENTITY_FIELDS.len() + k)
}

/// Appends the current state as one frame; `out` is the step that led to it (None at a start).
pub fn push_frame(sc: &Scenario, episode: usize, out: Option<&StepOutcome>, buf: &mut Vec<f32>) {
    let mask = |bits: &[bool; N_CHASERS]| {
        bits.iter()
            .enumerate()
            .map(|(i, &b)| (b as u32) << i)
            .sum::<u32>() as f32
    };
    buf.push(episode as f32);
    buf.push(sc.t as f32);
    buf.push(out.map_or(0.0, |o| mask(&o.searched)));
    buf.push(out.map_or(0.0, |o| mask(&o.fear)));
    buf.push(out.map_or(0.0, |o| o.terminated as u8 as f32));
    let w = &sc.world;
    for e in 0..N_ENTITIES {
        let p = w.position(e);
        let (heading, speed) = if e < N_MOVERS {
            (w.movers[e].heading, w.movers[e].speed)
        } else {
            (0.0, 0.0)
        };
        buf.extend_from_slice(&[p.x as f32, p.y as f32, heading as f32, speed as f32]);
        buf.push(w.radius(e) as f32);
    }
}
