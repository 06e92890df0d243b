//! The target's scripted behaviour (SPEC 1.3; `task.target`): the evading target's steering sum,
//! its look-ahead over [`EVADE_HEADINGS`] headings with the calibration's clearance and turn
//! brake, the random walk, and standing still. The task (`src/env/scenario.rs`) calls it once a
//! step before the world moves.

use glam::DVec2;

use super::scenario::{Scenario, EVADE_HEADINGS};
use crate::config::{Dynamics, TargetBehaviour};
use crate::env::world::wrap_angle;
use crate::rng::Rng;

impl Scenario {
    /// The scripted target's action for this step.
    pub(crate) fn target_policy(&mut self, rng: &mut Rng) -> [f64; 2] {
        let task = self.cfg.task;
        let me = *self.world.target();
        match task.target {
            TargetBehaviour::Static | TargetBehaviour::External | TargetBehaviour::Learned => {
                match self.world.cfg.dynamics {
                    Dynamics::Paper => [0.0, -1.0], // brake to a standstill
                    Dynamics::Mpe => [0.0, 0.0],    // damping stops it
                }
            }
            TargetBehaviour::Evade => {
                let mut flee = DVec2::ZERO;
                let mut nearest2 = f64::INFINITY;
                let clear2 = task.evade.clearance * task.evade.clearance;
                let mut within_clearance = 0; // for `hemmed_by`
                for c in self.world.chasers() {
                    let d = me.pos - c.pos;
                    let len2 = d.length_squared().max(1e-6);
                    flee += d / len2; // sum of (p_t - p_i) / |p_t - p_i|^2
                    nearest2 = nearest2.min(len2);
                    within_clearance += usize::from(len2 <= clear2);
                }
                let nearest = nearest2.sqrt();
                let mut dir = flee.normalize_or_zero() + self.repulsion(me.pos);
                dir += DVec2::new(rng.normal(), rng.normal()) * task.evade.noise;
                let (dir, free) = self.avoid_traps(me.pos, dir);
                // Hemmed in: no way out clears the chasers, so it stands; with `hemmed_by`,
                // only if that many chasers are near, and otherwise it runs.
                let hemmed = !free && within_clearance >= task.evade.hemmed_by;
                let frac = if hemmed {
                    0.0
                } else if !free || nearest < task.evade.panic_range {
                    1.0
                } else {
                    task.evade.cruise
                };
                // Slow down to turn back: at full speed its turning circle (radius 1.3 / 6 =
                // 0.22) would carry it into the chaser it is turning away from.
                let err = wrap_angle(dir.y.atan2(dir.x) - me.heading);
                let turn = 1.0 + task.evade.turn_brake * err.cos().min(0.0);
                self.steer(dir, frac * turn)
            }
            TargetBehaviour::Random => {
                self.walk_heading =
                    wrap_angle(self.walk_heading + rng.normal() * task.walk_turn_noise);
                let dir = DVec2::from_angle(self.walk_heading) + self.repulsion(me.pos);
                self.walk_heading = dir.y.atan2(dir.x);
                self.steer(dir, task.evade.cruise)
            }
        }
    }

    /// Where to run: of 16 headings, the one whose point `lookahead` ahead is farthest from the
    /// nearest chaser and clear of walls and obstacles, with the wanted direction `dir` (SPEC
    /// 1.3's flee-plus-repulsion sum) as a tie-breaker. The sum alone can balance in a corner
    /// pocket, where a lone chaser then catches the target; SPEC 1.3 wants the team, not one
    /// chaser, to corner it.
    ///
    /// With `task.evade.clearance` > 0 a heading is a way out only if its look-ahead segment
    /// stays that far from every chaser and clear of walls and obstacles; the second value says
    /// whether any heading is one. A lone chaser always leaves one (straight away from it, or
    /// along a wall); a team around the target, or chasers and a wall, can leave none. That is
    /// what makes the task need the team: the target, faster than any chaser, stops only when
    /// hemmed in.
    fn avoid_traps(&self, p: DVec2, dir: DVec2) -> (DVec2, bool) {
        let w = &self.world;
        let look = self.cfg.task.evade.lookahead;
        let r = w.cfg.target.radius;
        let want = dir.normalize_or_zero();
        if look <= 0.0 {
            return (dir, true);
        }
        let clear = self.cfg.task.evade.clearance;
        let reach = w.cfg.obstacle_radius + r;
        let lim = w.cfg.arena_half - r;
        // |p + L u - c|^2 = |p - c|^2 + 2 L u.(p - c) + L^2: each body's offset is computed
        // once and each heading costs a dot product per body. Bodies are the outer loop and the
        // 16 headings the inner one, so that the inner loop has a fixed length whatever the
        // world's counts (min and max do not depend on the order: the result is the same).
        const H: usize = EVADE_HEADINGS;
        let u = &self.headings;
        let sq = |d: DVec2, u: DVec2| d.length_squared() + 2.0 * look * u.dot(d) + look * look;
        // Overlap with a wall or an obstacle, at a steep cost per unit.
        let mut blocked: [f64; H] = std::array::from_fn(|k| {
            let q = p + u[k] * look;
            (q.x.abs() - lim).max(q.y.abs() - lim).max(0.0)
        });
        for o in &w.obstacles {
            let d = p - *o;
            for k in 0..H {
                let d2 = sq(d, u[k]);
                if d2 < reach * reach {
                    blocked[k] = blocked[k].max(reach - d2.max(0.0).sqrt());
                }
            }
        }
        // Room from the nearest chaser; and whether the heading passes every chaser at `clear`
        // or more: one that leads away from chaser c (u.d >= 0, d = p - c) never nears it.
        let mut room2 = [f64::INFINITY; H];
        let mut passes = [true; H];
        // With `task.evade.reach` > 0 a chaser's room is less the way it can go while the
        // target covers the look-ahead (`chaser_reach`, not the obstacles' `reach` above); the
        // squared form below is kept for 0 (the calibration's, bit for bit), and the credited
        // room is squared back for the comparison.
        let chaser_reach =
            self.cfg.task.evade.reach * w.cfg.chaser.max_speed * look / w.cfg.target.max_speed;
        for c in w.chasers() {
            let d = p - c.pos;
            for k in 0..H {
                let d2 = if chaser_reach > 0.0 {
                    // Apollonius: at a third, two thirds and all of the look-ahead, how far
                    // the target would be outside the disc the chaser can have covered by then.
                    let near = ((-u[k].dot(d)) / look).clamp(0.0, 1.0); // closest approach
                    let room = [near, 1.0 / 3.0, 2.0 / 3.0, 1.0]
                        .map(|f| (d + u[k] * (f * look)).length() - f * chaser_reach)
                        .into_iter()
                        .fold(f64::INFINITY, f64::min);
                    room.max(0.0) * room.max(0.0)
                } else {
                    sq(d, u[k])
                };
                room2[k] = room2[k].min(d2);
                let along = (-u[k].dot(d)).min(look);
                passes[k] &= along <= 0.0 || (d + u[k] * along).length_squared() >= clear * clear;
            }
        }
        let mut best = (f64::NEG_INFINITY, want);
        let mut best_free = (f64::NEG_INFINITY, None);
        for k in 0..H {
            // A little agreement with the wanted direction breaks ties.
            let score = room2[k].max(0.0).sqrt() + 0.3 * u[k].dot(want) - 20.0 * blocked[k];
            if score > best.0 {
                best = (score, u[k]);
            }
            if clear > 0.0 && blocked[k] == 0.0 && score > best_free.0 && passes[k] {
                best_free = (score, Some(u[k]));
            }
        }
        match (clear > 0.0, best_free.1) {
            (false, _) => (best.1, true),
            (true, Some(u)) => (u, true),
            (true, None) => (best.1, false),
        }
    }

    /// Push away from walls and obstacles closer than `repel_range`: `1/gap - 1/range` along
    /// the outward normal, so it is zero at the range and grows as the gap closes.
    fn repulsion(&self, p: DVec2) -> DVec2 {
        let range = self.cfg.task.evade.repel_range;
        let w = &self.world;
        let r = w.cfg.target.radius;
        let push = |gap: f64| 1.0 / gap.max(0.01) - 1.0 / range;
        let mut f = DVec2::ZERO;
        if range <= 0.0 {
            return f;
        }
        for axis in 0..2 {
            let x = p[axis];
            let gap = w.cfg.arena_half - x.abs() - r;
            if gap < range {
                f[axis] -= x.signum() * push(gap);
            }
        }
        for o in &w.obstacles {
            let d = p - *o;
            let len = d.length();
            let gap = len - w.cfg.obstacle_radius - r;
            if gap < range && len > 0.0 {
                f += d * (1.0 / len) * push(gap); // as normalize_or_zero rounds
            }
        }
        f
    }
}
