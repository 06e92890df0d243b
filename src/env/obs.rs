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
//! | 18 | 0 or 1 | `catcher` | with `task.obs_catcher`: 1 on the chaser nearest the target (the first of equals) while it is seen, else 0 |
//!
//! With `task.obs_frame = body` the relative vectors (`obstacles`, `chasers`, `target_pos`,
//! `target_vel`) are turned by minus the chaser's heading: (ahead, to the left); the heading and
//! the own position stay in the arena's axes.
//!
//! With `task.obs_target = bearing` `target_pos` holds the unit vector towards the target and
//! `target_seen` its distance (both 0 out of range): a net reads the direction as sharply at
//! the last 0.02 before eq. 15's window as across the arena, where the offset itself shrinks
//! to nothing just where the aim matters most.
//!
//! ```
//! use maddpg_e::obs::{field, obs_dim, obs_fields};
//! use maddpg_e::world::Team;
//! assert_eq!(obs_dim(Team::default()), 18);
//! assert_eq!(field("target_seen").unwrap().offset, 17);
//! let five = Team { chasers: 5, ..Team::default() };
//! assert_eq!(obs_dim(five), 22);
//! assert_eq!(obs_fields(five)[7].offset, 21);
//! let flagged = Team { obs_catcher: true, ..Team::default() };
//! assert_eq!((obs_dim(flagged), obs_fields(flagged)[8].len), (19, 1));
//! ```

use serde::Serialize;

use crate::env::scenario::Scenario;
use crate::env::world::Team;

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

/// The layout for `team`, in order; each field starts where the previous ended (`catcher`
/// holds nothing without `task.obs_catcher`).
pub fn obs_fields(team: Team) -> [ObsField; 9] {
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
        f("catcher", target + 5, team.obs_catcher as usize),
    ]
}

/// Length of one chaser's observation: `2 m + 2 n + 8` for `n` chasers and `m` obstacles,
/// 18 in the paper's world, one more with the catcher flag.
pub fn obs_dim(team: Team) -> usize {
    2 * team.obstacles + 2 * team.chasers + 8 + team.obs_catcher as usize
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
    let team = sc.cfg.team();
    let (n, dim) = (team.chasers, obs_dim(team));
    assert_eq!(out.len(), n * dim, "observation buffer size");
    let target = *w.target();
    let max_speed = w.cfg.chaser.max_speed;
    let body = sc.cfg.task.obs_frame == crate::config::ObsFrame::Body;
    let bearing = sc.cfg.task.obs_target == crate::config::ObsTarget::Bearing;
    let rel_target = |me: glam::DVec2| {
        let rel = target.pos - me;
        let d = rel.length();
        let seen = d <= sc.cfg.task.sense_range;
        match seen {
            // task.obs_target = bearing: the unit vector and the distance apart, so that the
            // direction stays as sharp at 0.02 as at 1 (eq. 15's window is 0.025 wide).
            true if bearing => {
                let u = rel.normalize_or_zero();
                [u.x, u.y, target.vel.x, target.vel.y, d]
            }
            true => [rel.x, rel.y, target.vel.x, target.vel.y, 1.0],
            false => [0.0; 5],
        }
    };
    // task.obs_catcher: the scripts' catcher (looked up only when flagged).
    let nearest = team.obs_catcher.then(|| w.nearest_chaser());
    // Field by field, in `obs_fields` order, each written through its own sub-slice.
    for (i, o) in out.chunks_exact_mut(dim).enumerate() {
        let me = w.movers[i];
        let (own, rest) = o.split_at_mut(5);
        let (obstacles, rest) = rest.split_at_mut(2 * team.obstacles);
        let (chasers, tail) = rest.split_at_mut(2 * (n - 1));
        let f = |v: f64| v as f32;
        // task.obs_frame = body: (v . dir, dir x v), ahead and to the left.
        let rot = |x: f64, y: f64| match body {
            true => [x * me.dir.x + y * me.dir.y, me.dir.x * y - me.dir.y * x],
            false => [x, y],
        };
        own.copy_from_slice(&[
            f(me.dir.x),
            f(me.dir.y),
            f(me.speed / max_speed),
            f(me.pos.x),
            f(me.pos.y),
        ]);
        for (xy, ob) in obstacles.chunks_exact_mut(2).zip(&w.obstacles) {
            let [x, y] = rot(ob.x - me.pos.x, ob.y - me.pos.y);
            xy.copy_from_slice(&[f(x), f(y)]);
        }
        let others = w.chasers().iter().enumerate().filter(|&(j, _)| j != i);
        for (xy, (_, c)) in chasers.chunks_exact_mut(2).zip(others) {
            let [x, y] = rot(c.pos.x - me.pos.x, c.pos.y - me.pos.y);
            xy.copy_from_slice(&[f(x), f(y)]);
        }
        let mut tv = rel_target(me.pos);
        [tv[0], tv[1]] = rot(tv[0], tv[1]);
        [tv[2], tv[3]] = rot(tv[2], tv[3]);
        for (t, v) in tail.iter_mut().zip(tv) {
            *t = f(v);
        }
        if let Some(nearest) = nearest {
            let seen = me.pos.distance(target.pos) <= sc.cfg.task.sense_range;
            tail[5] = (i == nearest && seen) as u8 as f32;
        }
    }
}
