//! Each chaser's observation: the layout, defined once here and exported to JavaScript. The
//! table is the paper's world (3 chasers, 2 obstacles); with `n` chasers and `m` obstacles the
//! `obstacles` field holds `2 m` values and `chasers` `2 (n - 1)` ([`obs_fields`]).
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
//! use maddpg_e::obs::{field, obs_dim, obs_fields};
//! use maddpg_e::world::Team;
//! assert_eq!(obs_dim(Team::default()), 18);
//! assert_eq!(field("target_seen").unwrap().offset, 17);
//! let five = Team { chasers: 5, obstacles: 2 };
//! assert_eq!(obs_dim(five), 22);
//! assert_eq!(obs_fields(five)[7].offset, 21);
//! ```

use serde::Serialize;

use crate::scenario::Scenario;
use crate::world::Team;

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

/// The layout for `team`, in order; each field starts where the previous ended.
pub fn obs_fields(team: Team) -> [ObsField; 8] {
    let (m, n) = (team.obstacles, team.chasers);
    let chasers = 5 + 2 * m;
    let target = chasers + 2 * (n - 1);
    [
        f("heading", 0, 2),
        f("speed", 2, 1),
        f("pos", 3, 2),
        f("obstacles", 5, 2 * m),
        f("chasers", chasers, 2 * (n - 1)),
        f("target_pos", target, 2),
        f("target_vel", target + 2, 2),
        f("target_seen", target + 4, 1),
    ]
}

/// Length of one chaser's observation: `2 m + 2 n + 8` for `n` chasers and `m` obstacles,
/// 18 in the paper's world.
pub fn obs_dim(team: Team) -> usize {
    2 * team.obstacles + 2 * team.chasers + 8
}

/// The field called `name` in the paper's world's layout.
pub fn field(name: &str) -> Option<ObsField> {
    obs_fields(Team::default())
        .into_iter()
        .find(|x| x.name == name)
}

/// Writes all chasers' observations, chaser after chaser, into `out` (`chasers * obs_dim`).
pub fn observe(sc: &Scenario, out: &mut [f32]) {
    let w = &sc.world;
    let team = w.team();
    let (n, dim) = (team.chasers, obs_dim(team));
    assert_eq!(out.len(), n * dim, "observation buffer size");
    let target = *w.target();
    let max_speed = w.cfg.chaser.max_speed;
    // Offsets of the chasers' and the target's fields (see `obs_fields`).
    let (oc, ot) = (5 + 2 * team.obstacles, 3 + 2 * team.obstacles + 2 * n);
    for i in 0..n {
        let me = w.movers[i];
        let o = &mut out[i * dim..(i + 1) * dim];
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
        for (slot, j) in (0..n).filter(|&j| j != i).enumerate() {
            put(oc + 2 * slot, w.movers[j].pos.x - me.pos.x);
            put(oc + 1 + 2 * slot, w.movers[j].pos.y - me.pos.y);
        }
        let rel = target.pos - me.pos;
        let seen = rel.length() <= sc.cfg.task.sense_range;
        let (rel, vel) = if seen {
            (rel, target.vel)
        } else {
            (glam::DVec2::ZERO, glam::DVec2::ZERO)
        };
        put(ot, rel.x);
        put(ot + 1, rel.y);
        put(ot + 2, vel.x);
        put(ot + 3, vel.y);
        put(ot + 4, if seen { 1.0 } else { 0.0 });
    }
}
