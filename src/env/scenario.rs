//! The target-search task on the world: starts, the target's behaviour, rewards, search success.
//!
//! | entity | index | count | radius | moves |
//! |---|---|---|---|---|
//! | chaser (the paper's agents, red) | 0..n | n = `world.chasers` (3) | 0.075 | the learners' actions |
//! | target (green) | n | 1 | 0.05 | `task.target`: evade, random, static, external or learned |
//! | obstacle (black) | n+1.. | `world.obstacles` (2) | 0.2 | never |
//!
//! Rewards per chaser and step (section 3.1 and eq. 5), kept apart in [`RewardParts`]:
//! r1 search bonus, r2 obstacle penalty, r3 crowding penalty, r4 bound penalty, and the distance
//! term `-0.1 d_i`. The emotion reward of eq. 13 is not here: it needs the whole episode, and the
//! trainer adds it.
//!
//! ```
//! use maddpg_e::config::Config;
//! use maddpg_e::rng::Rng;
//! use maddpg_e::scenario::Scenario;
//! let mut rng = Rng::new(1);
//! let mut sc = Scenario::new(&Config::default());
//! sc.reset(&mut rng);
//! let out = sc.step(&[[0.0, 1.0]; 3], None, &mut rng);
//! assert!(!out.terminated && !out.truncated);
//! assert!(out.rewards[0].distance < 0.0);
//! ```

use glam::DVec2;

use crate::config::{ChaserAction, Config, Criterion, Dynamics, Start, TargetBehaviour};
use crate::env::emotion::EpisodeCounts;
use crate::env::world::{wrap_angle, World, MAX_CHASERS, MAX_MOVERS};
use crate::rng::Rng;

/// Where every body starts: the chasers, the target and the obstacles.
#[derive(Clone, Debug, PartialEq)]
pub struct StartState {
    pub chasers: Vec<DVec2>,
    pub target: DVec2,
    pub obstacles: Vec<DVec2>,
}

impl StartState {
    /// The paper's Table 3 (which repeats its Obstacle2 row: there are two obstacles).
    pub fn table3(start: Start) -> Option<StartState> {
        let v = DVec2::new;
        match start {
            Start::Fixed1 => Some(StartState {
                chasers: vec![v(-0.60, 0.30), v(0.00, 0.50), v(0.50, -0.20)],
                target: v(0.00, 0.10),
                obstacles: vec![v(-0.10, -0.15), v(0.55, 0.55)],
            }),
            Start::Fixed2 => Some(StartState {
                chasers: vec![v(0.45, -0.15), v(0.60, 0.60), v(0.65, -0.52)],
                target: v(0.65, 0.00),
                obstacles: vec![v(0.40, 0.45), v(0.40, -0.55)],
            }),
            Start::Random => None,
        }
    }
}

/// One chaser's reward at one step, term by term.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardParts {
    /// Eq. 5's `-0.1 * d_i`.
    pub distance: f64,
    /// r1: the search bonus.
    pub search: f64,
    /// r2: the obstacle penalty.
    pub obstacle: f64,
    /// r3: the penalty for overlapping other chasers.
    pub crowd: f64,
    /// r4: the penalty for nearing the bounds.
    pub bound: f64,
}

impl RewardParts {
    /// The environmental reward set r^e = r1 + r2 + r3 + r4 (what eq. 13 scales).
    pub fn env(&self) -> f64 {
        self.search + self.obstacle + self.crowd + self.bound
    }

    /// The extrinsic reward of eq. 5, without its emotion term: `-0.1 d_i + r^e_i`.
    pub fn extrinsic(&self) -> f64 {
        self.distance + self.env()
    }

    /// Every term times `s` (a sum of parts into a mean).
    pub fn scaled(&self, s: f64) -> RewardParts {
        RewardParts {
            distance: s * self.distance,
            search: s * self.search,
            obstacle: s * self.obstacle,
            crowd: s * self.crowd,
            bound: s * self.bound,
        }
    }
}

/// Term by term.
impl std::ops::AddAssign for RewardParts {
    fn add_assign(&mut self, o: RewardParts) {
        self.distance += o.distance;
        self.search += o.search;
        self.obstacle += o.obstacle;
        self.crowd += o.crowd;
        self.bound += o.bound;
    }
}

/// What one step produced. The per-chaser arrays hold `world.chasers` entries; the rest, up
/// to [`MAX_CHASERS`], stay at their defaults (fixed arrays keep a step free of allocation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepOutcome {
    pub rewards: [RewardParts; MAX_CHASERS],
    /// Chaser i searched the target this step (criterion `task.criterion`).
    pub searched: [bool; MAX_CHASERS],
    /// Chaser i collided with an obstacle, another chaser or a bound (the paper's state 3).
    pub fear: [bool; MAX_CHASERS],
    /// Chaser i's distance to the target.
    pub distance: [f64; MAX_CHASERS],
    /// Chaser i is as close as the criterion asks but overlaps a teammate or an obstacle, so it
    /// has not searched the target (eq. 15's overlap clauses; never under `touch`).
    pub blocked: [bool; MAX_CHASERS],
    /// A search success ended the episode: the bootstrap is masked.
    pub terminated: bool,
    /// The episode ran out of steps: the bootstrap is kept.
    pub truncated: bool,
}

/// What the emotion module needs of an episode, gathered step by step, and two diagnostics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeTally {
    /// Number of chasers (the entries of the arrays below that count).
    pub chasers: usize,
    /// Chaser i searched the target at least once.
    pub searched: [bool; MAX_CHASERS],
    /// Chaser i collided at least once.
    pub feared: [bool; MAX_CHASERS],
    /// Sum over steps of chaser i's distance term `-0.1 d_i`.
    pub distance_sum: [f64; MAX_CHASERS],
    pub steps: usize,
    /// Chaser-steps in collision.
    pub collisions: usize,
    /// The step (1-based) at which the target was searched.
    pub success_step: Option<usize>,
    /// The closest any chaser came to the target (infinite before the first step).
    pub closest: f64,
    /// Chaser-steps blocked inside eq. 15's window (see [`StepOutcome::blocked`]).
    pub blocked: usize,
}

impl EpisodeTally {
    /// An empty tally for `chasers` chasers.
    pub fn new(chasers: usize) -> Self {
        EpisodeTally {
            chasers,
            searched: [false; MAX_CHASERS],
            feared: [false; MAX_CHASERS],
            distance_sum: [0.0; MAX_CHASERS],
            steps: 0,
            collisions: 0,
            success_step: None,
            closest: f64::INFINITY,
            blocked: 0,
        }
    }

    fn record(&mut self, out: &StepOutcome) {
        self.steps += 1;
        for i in 0..self.chasers {
            self.searched[i] |= out.searched[i];
            self.feared[i] |= out.fear[i];
            self.distance_sum[i] += out.rewards[i].distance;
            self.collisions += out.fear[i] as usize;
            self.closest = self.closest.min(out.distance[i]);
            self.blocked += out.blocked[i] as usize;
        }
        if out.terminated && self.success_step.is_none() {
            self.success_step = Some(self.steps);
        }
    }

    /// K_joy, K_sad, K_fear and r_sad (SPEC 3: r_sad is the mean over the sad chasers and the
    /// episode's steps of their distance term; 0 when no chaser is sad).
    pub fn counts(&self) -> EpisodeCounts {
        let k_joy = self.searched.iter().filter(|&&s| s).count();
        let k_sad = self.chasers - k_joy;
        let k_fear = self.feared.iter().filter(|&&f| f).count();
        let sad_sum: f64 = (0..self.chasers)
            .filter(|&i| !self.searched[i])
            .map(|i| self.distance_sum[i])
            .sum();
        let r_sad = if k_sad == 0 || self.steps == 0 {
            0.0
        } else {
            sad_sum / (k_sad * self.steps) as f64
        };
        EpisodeCounts {
            k_joy,
            k_sad,
            k_fear,
            r_sad,
        }
    }
}

/// The task: a world, the step counter and the episode's tally.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub cfg: Config,
    pub world: World,
    /// Steps taken in this episode.
    pub t: usize,
    pub tally: EpisodeTally,
    /// The `random` target's wandering heading.
    pub(crate) walk_heading: f64,
    /// The evading target's candidate directions, computed once (`src/env/target.rs`).
    pub(crate) headings: [DVec2; EVADE_HEADINGS],
}

/// How many directions the evading target considers.
pub(crate) const EVADE_HEADINGS: usize = 16;

impl Scenario {
    /// A scenario for `cfg` (assumed validated), at the origin until [`Scenario::reset`].
    pub fn new(cfg: &Config) -> Scenario {
        Scenario {
            cfg: cfg.clone(),
            world: World::new(cfg.world),
            t: 0,
            tally: EpisodeTally::new(cfg.world.chasers),
            walk_heading: 0.0,
            headings: std::array::from_fn(|k| {
                DVec2::from_angle(std::f64::consts::TAU * k as f64 / EVADE_HEADINGS as f64)
            }),
        }
    }

    /// Starts an episode at `task.start` (random starts draw from `rng`).
    pub fn reset(&mut self, rng: &mut Rng) {
        let start = match StartState::table3(self.cfg.task.start) {
            Some(s) => s,
            None => self.random_start(rng),
        };
        let movers = self.world.movers.len();
        let mut headings = [0.0; MAX_MOVERS];
        if self.cfg.task.start == Start::Random {
            for h in &mut headings[..movers] {
                *h = rng.uniform(-1.0, 1.0) * std::f64::consts::PI;
            }
        }
        self.reset_to(&start, &headings[..movers]);
    }

    /// Starts an episode at `start`, movers at rest with the given headings (chasers, then the
    /// target). `start` must hold `world.chasers` chasers and `world.obstacles` obstacles.
    pub fn reset_to(&mut self, start: &StartState, headings: &[f64]) {
        let target = self.world.target_index();
        assert!(
            start.chasers.len() == target
                && start.obstacles.len() == self.world.obstacles.len()
                && headings.len() == target + 1,
            "a start of {} chasers, {} obstacles and {} headings for a world of {} and {}",
            start.chasers.len(),
            start.obstacles.len(),
            headings.len(),
            target,
            self.world.obstacles.len()
        );
        for (i, p) in start.chasers.iter().enumerate() {
            self.world.place_mover(i, *p, headings[i], 0.0);
        }
        self.world
            .place_mover(target, start.target, headings[target], 0.0);
        self.world.obstacles.copy_from_slice(&start.obstacles);
        self.world.contacts = Default::default();
        self.t = 0;
        self.tally = EpisodeTally::new(target);
        self.walk_heading = self.world.target().heading;
    }

    /// Obstacles uniform in the obstacle box, movers in the mover box, rejection-sampled so that
    /// no two discs overlap (SPEC 1.2).
    fn random_start(&self, rng: &mut Rng) -> StartState {
        let w = &self.world;
        let (mb, ob) = (
            self.cfg.task.random_mover_box,
            self.cfg.task.random_obstacle_box,
        );
        let team = w.counts();
        let mut placed: Vec<(DVec2, f64)> = Vec::with_capacity(team.entities());
        let mut draw = |b: f64, r: f64, placed: &mut Vec<(DVec2, f64)>| {
            // A generous bound on tries: the default geometry needs a handful; an absurd config
            // (discs that cannot fit) takes the last draw rather than spinning forever.
            let mut p = DVec2::ZERO;
            for _ in 0..10_000 {
                p = DVec2::new(rng.uniform(-b, b), rng.uniform(-b, b));
                if placed.iter().all(|(q, rq)| p.distance(*q) >= r + rq) {
                    break;
                }
            }
            placed.push((p, r));
            p
        };
        let obstacles = (0..team.obstacles)
            .map(|_| draw(ob, w.cfg.obstacle_radius, &mut placed))
            .collect();
        let chasers = (0..team.chasers)
            .map(|_| draw(mb, w.cfg.chaser.radius, &mut placed))
            .collect();
        let target = draw(mb, w.cfg.target.radius, &mut placed);
        StartState {
            chasers,
            target,
            obstacles,
        }
    }

    /// One step: the chasers' actions (one per chaser), the target's action (`target_action`
    /// is used only by the `external` and `learned` behaviours; `None` means no action),
    /// physics, rewards, success.
    pub fn step(
        &mut self,
        chaser_actions: &[[f64; 2]],
        target_action: Option<[f64; 2]>,
        rng: &mut Rng,
    ) -> StepOutcome {
        let target = match self.cfg.task.target {
            TargetBehaviour::External | TargetBehaviour::Learned => {
                target_action.unwrap_or([0.0, 0.0])
            }
            _ => self.target_policy(rng),
        };
        let n = self.world.target_index();
        assert_eq!(chaser_actions.len(), n, "one action per chaser");
        let mut actions = [[0.0; 2]; MAX_MOVERS];
        actions[..n].copy_from_slice(chaser_actions);
        if self.cfg.task.chaser_action == ChaserAction::Speed {
            for (i, a) in actions[..n].iter_mut().enumerate() {
                a[1] = self.speed_servo(i, a[1]);
            }
        }
        actions[n] = target;
        // task.swept: where each chaser stood relative to the target before the step (read
        // only under task.swept; zeros otherwise).
        let mut before = [DVec2::ZERO; MAX_CHASERS];
        if self.cfg.task.swept {
            for (b, m) in before.iter_mut().zip(&self.world.movers[..n]) {
                *b = m.pos - self.world.target().pos;
            }
        }
        self.world.step(&actions[..=n]);
        self.t += 1;
        let out = self.evaluate(&before[..n]);
        self.tally.record(&out);
        out
    }

    /// Rewards, collisions and search success of the current state; `before` holds each
    /// chaser's offset from the target at the step's start (used by `task.swept`).
    fn evaluate(&self, before: &[DVec2]) -> StepOutcome {
        let w = &self.world;
        let r = &self.cfg.reward;
        let rc = w.cfg.chaser.radius;
        let rt = w.cfg.target.radius;
        let n = w.target_index();
        let pt = w.target().pos;
        let mut out = StepOutcome::default();
        for (i, &start) in before.iter().enumerate().take(n) {
            let pi = w.movers[i].pos;
            let d = pi.distance(pt);
            let part = &mut out.rewards[i];
            // eq. 5's -c d_i
            part.distance = -r.distance_coef * d;

            let hit_obstacle = w.contacts.obstacle[i];
            if hit_obstacle {
                part.obstacle = r.obstacle_penalty; // r2
            }
            let mut crowded = false;
            for j in (0..n).filter(|&j| j != i) {
                // Squared distances first: most pairs are apart, and need no square root.
                let d2 = pi.distance_squared(w.movers[j].pos);
                if d2 < 4.0 * rc * rc {
                    crowded = true;
                    part.crowd -= r.lambda / d2.sqrt().max(r.crowd_min_dist); // r3
                }
            }
            let edge = pi.x.abs().max(pi.y.abs());
            let at_bound = edge >= r.bound_start;
            if at_bound {
                part.bound = -r.bound_scale * (edge - r.bound_start); // r4
            }
            out.fear[i] = hit_obstacle || crowded || at_bound || w.contacts.wall[i];

            out.distance[i] = d;
            // task.swept: the closest the two came during the step, both going straight.
            let closest = match self.cfg.task.swept {
                true => closest_on_segment(start, pi - pt),
                false => d,
            };
            out.searched[i] = match self.cfg.task.criterion {
                // eq. 15: no overlap with chasers or obstacles, and |D_i - D_t| <= R_i - R_t.
                Criterion::Contain => {
                    let inside = closest <= rc - rt;
                    out.blocked[i] = inside && (hit_obstacle || crowded);
                    inside && !out.blocked[i]
                }
                Criterion::Touch => closest <= rc + rt,
            };
            if out.searched[i] {
                part.search = r.search_bonus; // r1
            }
        }
        out.terminated = out.searched.iter().any(|&s| s);
        out.truncated = !out.terminated && self.t >= self.cfg.task.episode_len;
        out
    }

    /// `task.chaser_action = speed`: eq. 4's acceleration action that brings chaser `i` as
    /// near as it can in one step to the speed `(a1 + 1) / 2 * max_speed` that `a1` asks for.
    fn speed_servo(&self, i: usize, a1: f64) -> f64 {
        let max_speed = self.world.spec(i).max_speed;
        self.accel_to_speed(i, (a1.clamp(-1.0, 1.0) + 1.0) / 2.0 * max_speed)
    }

    /// Eq. 4's a1 (clamped to [-1, 1]) that brings mover `i` as near to speed `want` as one step
    /// can: the speed servo's and the scripted steering's one rule.
    fn accel_to_speed(&self, i: usize, want: f64) -> f64 {
        let w = &self.world;
        let spec = w.spec(i);
        ((want - w.movers[i].speed) / (spec.accel * w.cfg.dt)).clamp(-1.0, 1.0)
    }

    /// The action that moves the target along `dir` at `frac` of its top speed (also how the
    /// page turns arrow keys into the target's action).
    pub fn steer(&self, dir: DVec2, frac: f64) -> [f64; 2] {
        self.steer_mover(self.world.target_index(), dir, frac)
    }

    /// The action that moves mover `i` (a chaser, or the target) along `dir` at `frac` of its
    /// top speed: the scripted teams steer chasers with it.
    #[inline]
    pub fn steer_mover(&self, i: usize, dir: DVec2, frac: f64) -> [f64; 2] {
        let w = &self.world;
        let spec = *w.spec(i);
        let me = w.movers[i];
        match w.cfg.dynamics {
            Dynamics::Paper => {
                let want = if dir == DVec2::ZERO {
                    me.heading
                } else {
                    dir.y.atan2(dir.x)
                };
                let turn = wrap_angle(want - me.heading) / (spec.turn_rate * w.cfg.dt);
                let chaser = i < w.target_index();
                let a1 = match self.cfg.task.chaser_action {
                    // The wanted speed itself; `step` turns it into the same acceleration.
                    ChaserAction::Speed if chaser => 2.0 * frac - 1.0,
                    _ => self.accel_to_speed(i, frac * spec.max_speed),
                };
                [turn.clamp(-1.0, 1.0), a1.clamp(-1.0, 1.0)]
            }
            Dynamics::Mpe => {
                let a = dir.normalize_or_zero() * frac;
                [a.x, a.y]
            }
        }
    }
}

/// The distance from the origin to the segment from `a` to `b`: how close two movers came
/// during a step in which their offset went straight from `a` to `b`.
///
/// ```
/// use glam::DVec2;
/// use maddpg_e::scenario::closest_on_segment;
/// // passing the target 0.02 to its side, from 0.05 behind to 0.05 beyond
/// let d = closest_on_segment(DVec2::new(-0.05, 0.02), DVec2::new(0.05, 0.02));
/// assert!((d - 0.02).abs() < 1e-12);
/// assert_eq!(closest_on_segment(DVec2::new(0.3, 0.4), DVec2::new(0.6, 0.8)), 0.5);
/// ```
pub fn closest_on_segment(a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let s = match len2 > 0.0 {
        true => (-a.dot(ab) / len2).clamp(0.0, 1.0),
        false => 0.0,
    };
    (a + s * ab).length()
}
