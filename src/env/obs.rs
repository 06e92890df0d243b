//! Each chaser's observation: the layout, defined once here and exported to JavaScript.
//!
//! | offset | len | field | meaning |
//! |---|---|---|---|
//! | 0 | 2 | `heading` | own heading (cos, sin) |
//! | 2 | 1 | `speed` | own speed / max speed |
//! | 3 | 2 | `pos` | own position |
//! | 5 | 4 | `obstacles` | the 2 obstacles' positions, relative to self |
//! | 9 | 4 | `chasers` | the 2 other chasers' positions (in index order), relative to self |
//! | 13 | 2 | `target_pos` | the target's position relative to self (0 out of range) |
//! | 15 | 2 | `target_vel` | the target's velocity (0 out of range) |
//! | 17 | 1 | `target_seen` | 1 if the target is within `task.sense_range`, else 0 |
//!
//! ```
//! use maddpg_e::obs::{field, OBS_DIM};
//! assert_eq!(OBS_DIM, 18);
//! assert_eq!(field("target_seen").unwrap().offset, 17);
//! ```

use serde::Serialize;

use crate::scenario::Scenario;
use crate::world::{N_CHASERS, TARGET};

/// One named slice of an observation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ObsField {
    pub name: &'static str,
    pub offset: usize,
    pub len: usize,
}

const fn f(name: &'static str, offset: usize, len: usize) -> ObsField {
    ObsField { name, offset, len }
}

/// The layout, in order; each field starts where the previous ended.
pub const OBS_FIELDS: [ObsField; 8] = [
    f("heading", 0, 2),
    f("speed", 2, 1),
    f("pos", 3, 2),
    f("obstacles", 5, 4),
    f("chasers", 9, 4),
    f("target_pos", 13, 2),
    f("target_vel", 15, 2),
    f("target_seen", 17, 1),
];

/// Length of one chaser's observation.
pub const OBS_DIM: usize = 18;

/// The field called `name`.
pub fn field(name: &str) -> Option<ObsField> {
    OBS_FIELDS.iter().copied().find(|x| x.name == name)
}

/// Writes all chasers' observations, chaser after chaser, into `out` (`N_CHASERS * OBS_DIM`).
pub fn observe(sc: &Scenario, out: &mut [f32]) {
    assert_eq!(out.len(), N_CHASERS * OBS_DIM, "observation buffer size");
    let w = &sc.world;
    let target = w.movers[TARGET];
    let max_speed = w.cfg.chaser.max_speed;
    for i in 0..N_CHASERS {
        let me = w.movers[i];
        let o = &mut out[i * OBS_DIM..(i + 1) * OBS_DIM];
        let mut put = |k: usize, v: f64| o[k] = v as f32;
        put(0, me.dir.x);
        put(1, me.dir.y);
        put(2, me.speed / max_speed);
        put(3, me.pos.x);
        put(4, me.pos.y);
        for (j, ob) in w.obstacles.iter().enumerate() {
            put(5 + 2 * j, ob.x - me.pos.x);
            put(6 + 2 * j, ob.y - me.pos.y);
        }
        for (slot, j) in (0..N_CHASERS).filter(|&j| j != i).enumerate() {
            put(9 + 2 * slot, w.movers[j].pos.x - me.pos.x);
            put(10 + 2 * slot, w.movers[j].pos.y - me.pos.y);
        }
        let rel = target.pos - me.pos;
        let seen = rel.length() <= sc.cfg.task.sense_range;
        let (rel, vel) = if seen {
            (rel, target.vel)
        } else {
            (glam::DVec2::ZERO, glam::DVec2::ZERO)
        };
        put(13, rel.x);
        put(14, rel.y);
        put(15, vel.x);
        put(16, vel.y);
        put(17, if seen { 1.0 } else { 0.0 });
    }
}
