//! Bodies and physics for both dynamics; no rewards, no task.
//!
//! The step is MPE's `World.step` pipeline: action forces, environment forces, integrate. Two
//! dynamics share the bodies (SPEC 1.1):
//!
//! - `paper`, eq. 4: heading alpha and speed v per mover, `alpha += a0 * turn_rate * dt`,
//!   `v = clamp(v + a1 * accel * dt, 0, max_speed)`, `p += v (cos alpha, sin alpha) dt`; then
//!   obstacles and walls are solid: a mover that overlaps one is projected onto its surface.
//! - `mpe`, MPE2's `core.World`: `p += v dt`, then `v = v (1 - damping) + F/m dt`, then |v| is
//!   clipped to max_speed (PettingZoo PR #970's order). F is the action force `a * accel` plus
//!   soft contacts between every pair of entities; obstacles never move; no walls.
//!
//! Entities are indexed as MPE2 orders them: chasers `0..n`, target `n`, obstacles after it
//! (`n = world.chasers`, the paper's 3: chasers `0..3`, target `3`, obstacles `4..6`).
//!
//! ```
//! use maddpg_e::config::WorldConfig;
//! use maddpg_e::world::World;
//! let mut w = World::new(WorldConfig::default());
//! let target = w.target_index(); // 3: after the chasers 0, 1, 2
//! w.obstacles = vec![glam::DVec2::new(0.5, 0.5), glam::DVec2::new(-0.5, 0.5)];
//! w.place_mover(target, glam::DVec2::ZERO, 0.0, 0.0);
//! w.step(&[[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 1.0]]);
//! // eq. 4: v = 0 + 1 * 4.0 * 0.1 = 0.4, then x = 0.4 * 0.1.
//! assert!((w.target().pos.x - 0.04).abs() < 1e-12);
//! ```

use glam::DVec2;

use crate::config::{BodySpec, Dynamics, WorldConfig};

// The counts every array is sized by are the config's (so that `config` imports nothing of
// `env`); the world's paths name them as before.
pub use crate::config::{Team, MAX_CHASERS, MAX_ENTITIES, MAX_MOVERS, MAX_OBSTACLES};

/// The state of one moving disc. In `paper` dynamics `heading` and `speed` are the state and
/// `vel` is derived; in `mpe` dynamics `vel` is the state and the other two are derived.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Mover {
    pub pos: DVec2,
    pub vel: DVec2,
    /// Radians in (-pi, pi].
    pub heading: f64,
    /// (cos, sin) of the heading, kept beside it so that observers need no trigonometry.
    pub dir: DVec2,
    pub speed: f64,
}

/// What each mover touched during the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contacts {
    /// Overlapped (mpe) or was pushed out of (paper) an obstacle.
    pub obstacle: [bool; MAX_MOVERS],
    /// Was stopped by a wall (paper only: mpe has no walls).
    pub wall: [bool; MAX_MOVERS],
}

/// The arena: movers, static obstacles and the constants that move them.
#[derive(Clone, Debug)]
pub struct World {
    pub cfg: WorldConfig,
    /// `cfg.chasers` chasers, then the target.
    pub movers: Vec<Mover>,
    /// `cfg.obstacles` obstacle centres.
    pub obstacles: Vec<DVec2>,
    pub contacts: Contacts,
}

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    a - TAU * ((a - PI) / TAU).ceil()
}

/// `log(1 + e^x)` as numpy's `logaddexp(0, x)` computes it.
fn logaddexp0(x: f64) -> f64 {
    x.max(0.0) + (-x.abs()).exp().ln_1p()
}

impl World {
    /// A world with every body at the origin, at rest (place them before stepping).
    pub fn new(cfg: WorldConfig) -> World {
        World {
            cfg,
            movers: vec![
                Mover {
                    dir: DVec2::X,
                    ..Mover::default()
                };
                cfg.chasers + 1
            ],
            obstacles: vec![DVec2::ZERO; cfg.obstacles],
            contacts: Contacts::default(),
        }
    }

    /// How many of each body ([`WorldConfig::counts`]: without the observation's layout).
    pub fn counts(&self) -> Team {
        self.cfg.counts()
    }

    /// Index of the target among the movers (after the last chaser).
    pub fn target_index(&self) -> usize {
        self.cfg.chasers
    }

    /// The target.
    pub fn target(&self) -> &Mover {
        &self.movers[self.cfg.chasers]
    }

    /// The chasers.
    pub fn chasers(&self) -> &[Mover] {
        &self.movers[..self.cfg.chasers]
    }

    /// The chaser nearest the target, the first of equals: the catcher of every scripted team
    /// and the one `task.obs_catcher` flags.
    pub fn nearest_chaser(&self) -> usize {
        let t = self.target().pos;
        let d = |i: usize| self.movers[i].pos.distance(t);
        (0..self.cfg.chasers)
            .min_by(|&a, &b| d(a).total_cmp(&d(b)))
            .expect("there are chasers")
    }

    /// The size and limits of mover `i`.
    pub fn spec(&self, i: usize) -> &BodySpec {
        if i == self.cfg.chasers {
            &self.cfg.target
        } else {
            &self.cfg.chaser
        }
    }

    /// Radius of entity `e` (movers, then obstacles).
    pub fn radius(&self, e: usize) -> f64 {
        if e < self.movers.len() {
            self.spec(e).radius
        } else {
            self.cfg.obstacle_radius
        }
    }

    /// Position of entity `e` (movers, then obstacles).
    pub fn position(&self, e: usize) -> DVec2 {
        if e < self.movers.len() {
            self.movers[e].pos
        } else {
            self.obstacles[e - self.movers.len()]
        }
    }

    /// Puts mover `i` at `pos`, heading `heading`, moving at `speed` along it.
    pub fn place_mover(&mut self, i: usize, pos: DVec2, heading: f64, speed: f64) {
        let heading = wrap_angle(heading);
        let dir = DVec2::from_angle(heading);
        self.movers[i] = Mover {
            pos,
            vel: speed * dir,
            heading,
            dir,
            speed,
        };
    }

    /// Puts mover `i` at `pos` with velocity `vel` (heading along it; 0 when at rest).
    pub fn place_mover_vel(&mut self, i: usize, pos: DVec2, vel: DVec2) {
        let speed = vel.length();
        let (heading, dir) = if speed > 0.0 {
            (vel.y.atan2(vel.x), vel / speed)
        } else {
            (0.0, DVec2::X)
        };
        self.movers[i] = Mover {
            pos,
            vel,
            heading,
            dir,
            speed,
        };
    }

    /// Advances one step of `dt` under `actions`, one per mover (chasers, then the target),
    /// each in [-1, 1]^2 (paper: steer and throttle; mpe: the force direction).
    pub fn step(&mut self, actions: &[[f64; 2]]) {
        assert_eq!(actions.len(), self.movers.len(), "one action per mover");
        self.contacts = Contacts::default();
        match self.cfg.dynamics {
            Dynamics::Paper => self.step_paper(actions),
            Dynamics::Mpe => self.step_mpe(actions),
        }
    }

    /// Eq. 4, then solid obstacles and walls.
    fn step_paper(&mut self, actions: &[[f64; 2]]) {
        let dt = self.cfg.dt;
        for (i, a) in actions.iter().enumerate() {
            let spec = *self.spec(i);
            let m = &mut self.movers[i];
            // eq. 4: turn, accelerate (clamped to [min_speed, max_speed], SPEC: [0, max_speed]),
            // move along the heading.
            m.heading = wrap_angle(m.heading + a[0] * spec.turn_rate * dt);
            m.speed = (m.speed + a[1] * spec.accel * dt).clamp(spec.min_speed, spec.max_speed);
            m.dir = DVec2::from_angle(m.heading);
            m.pos += m.speed * m.dir * dt;
            m.vel = m.speed * m.dir;
            self.resolve_solids(i);
        }
    }

    /// Projects mover `i` out of the obstacles, then inside the walls (the walls win).
    fn resolve_solids(&mut self, i: usize) {
        let r = self.spec(i).radius;
        let reach = r + self.cfg.obstacle_radius;
        let heading_dir = self.movers[i].dir;
        for &o in &self.obstacles {
            let d = self.movers[i].pos - o;
            let dist = d.length();
            if dist < reach {
                // A centre exactly on the obstacle's is pushed back along its own heading.
                let n = if dist > 0.0 { d / dist } else { -heading_dir };
                self.movers[i].pos = o + n * reach;
                self.contacts.obstacle[i] = true;
            }
        }
        let lim = self.cfg.arena_half - r;
        let p = self.movers[i].pos;
        let clamped = p.clamp(DVec2::splat(-lim), DVec2::splat(lim));
        if clamped != p {
            self.movers[i].pos = clamped;
            self.contacts.wall[i] = true;
        }
    }

    /// MPE2's `World.step`: action forces, contact forces, integrate.
    fn step_mpe(&mut self, actions: &[[f64; 2]]) {
        let mpe = self.cfg.mpe;
        // apply_action_force: u = a * accel (MPE2 `_set_action`'s sensitivity).
        let (n_movers, n_entities) = (self.movers.len(), self.movers.len() + self.obstacles.len());
        let mut force = [DVec2::ZERO; MAX_ENTITIES];
        for (i, a) in actions.iter().enumerate() {
            force[i] = DVec2::new(a[0], a[1]) * self.spec(i).accel;
        }
        // apply_environment_force: a soft contact between every pair, in MPE2's pair order.
        for a in 0..n_entities {
            for b in a + 1..n_entities {
                let delta = self.position(a) - self.position(b);
                let dist = delta.length();
                if dist == 0.0 {
                    continue; // MPE2 divides by zero here; we leave coincident centres be.
                }
                let dmin = self.radius(a) + self.radius(b);
                let k = mpe.contact_margin;
                let penetration = logaddexp0(-(dist - dmin) / k) * k;
                let f = mpe.contact_force * delta / dist * penetration;
                force[a] += f;
                force[b] -= f;
            }
        }
        // integrate_state, in PettingZoo PR #970's order.
        let dt = self.cfg.dt;
        for (i, f) in force.iter().enumerate().take(n_movers) {
            let max_speed = self.spec(i).max_speed;
            let m = &mut self.movers[i];
            m.pos += m.vel * dt;
            m.vel *= 1.0 - mpe.damping;
            m.vel += *f / mpe.mass * dt;
            let speed = m.vel.length();
            if speed > max_speed {
                m.vel = m.vel / speed * max_speed;
            }
            m.speed = m.vel.length();
            if m.speed > 0.0 {
                m.heading = m.vel.y.atan2(m.vel.x);
                m.dir = m.vel / m.speed;
            }
        }
        for i in 0..n_movers {
            let reach = self.radius(i) + self.cfg.obstacle_radius;
            self.contacts.obstacle[i] = self
                .obstacles
                .iter()
                .any(|o| self.movers[i].pos.distance(*o) < reach);
        }
    }
}
