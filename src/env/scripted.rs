//! Scripted reference teams, so that the task can be judged without learning:
//!
//! - `still`: every chaser brakes and stands where it starts: the team a learner that has
//!   learned only to keep out of harm's way resembles, and the return it must beat;
//! - `greedy`: every chaser heads straight for the target at full speed;
//! - `nearest`: whichever chaser is nearest the target goes in (as `encircle`'s catcher does)
//!   while the other two stand where they are and keep clear of it: no formation at all, only
//!   chasers that stand in the target's way. A check of the calibration (docs/TUNING.md,
//!   "Calibration"): it contains the target about as often as `encircle`;
//! - `encircle`: the paper's "encircling strategy". The chasers take stations 120 degrees apart
//!   on a ring around the target, one on the side it would escape to (away from the chasers'
//!   centroid), each station assigned to the chaser that makes the total way shortest. Once the
//!   ring is formed, or the target stands (the evading target stops only when hemmed in), the
//!   chaser nearest the target goes in, aiming where the target will be and braking to land on
//!   it, while the other two brake onto a tighter ring and keep clear of the catcher, so that it
//!   overlaps no teammate (eq. 15 forbids it). Walls bound the stations (a station beyond a wall
//!   is pulled inside: the wall closes that side), and chasers steer around obstacles;
//! - `gather`: `nearest` while the catcher is on its way; once it is within 0.3 of the target
//!   (or the target stands), the other two come straight in to 0.27 of the target, so that the
//!   catch is the team's (tuning log "The holders come in late");
//! - `wait`: `gather`, but the catcher stands off at 0.3 from the target until a holder is
//!   within 0.28 of it (or over the episode's last 5 steps), and only then lands: the catch is
//!   the team's even where one chaser's rush would make it alone (tuning log "A catcher that
//!   waits"). Its chasers that stand turn on the spot to face the target.
//!
//! ```
//! use maddpg_e::config::Config;
//! use maddpg_e::evaluate::evaluate;
//! use maddpg_e::scripted::Policy;
//! let mut cfg = Config::default();
//! cfg.task.target = maddpg_e::config::TargetBehaviour::Static;
//! cfg.task.criterion = maddpg_e::config::Criterion::Touch;
//! // Against a target at rest, the greedy team touches it in every episode (containing it,
//! // eq. 15, is another matter: see docs/TUNING.md's calibration table).
//! let ev = evaluate(&cfg, 2, 1, false, |sc, _| Ok(Policy::Greedy.actions(sc))).unwrap();
//! assert_eq!(ev.successes, 2);
//! ```

use glam::DVec2;

use crate::env::scenario::Scenario;
use crate::error::{Error, Result};

/// The ring's radius while the chasers take their stations: inside the evading target's
/// clearance (0.4) at every heading, since a ring of radius R passes a heading through its
/// widest gap at R sin 60 = 0.30.
const RING: f64 = 0.35;
/// The ring the two holding chasers keep while the third goes in: more than two chaser radii
/// (0.15) from the catcher on the target, so that eq. 15's no-overlap clause holds.
const HOLD: f64 = 0.25;
/// How near the target `gather`'s holders come: inside a team catch's 0.3.
const GATHER: f64 = 0.27;
/// `gather`'s holders come in once the catcher is this near the target.
const GATHER_AT: f64 = 0.3;
/// `wait`'s catcher stands off this far from the target (at `GATHER_AT`, so that the holders
/// start in as it gets there) until a holder is in.
const WAIT_AT: f64 = GATHER_AT;
/// A holder this near the target lets `wait`'s catcher go in: inside a team catch's 0.3, so
/// that it is still within 0.3 when the catcher lands.
const WAIT_IN: f64 = 0.28;
/// `wait`'s catcher goes in whatever the holders do over an episode's last this many steps
/// (from step 45 of 50; from 0.3 it lands in 3-4).
const WAIT_LAST: usize = 5;
/// A chaser this close to its station counts as in place.
const IN_PLACE: f64 = 0.12;
/// Holders keep this far from the catcher (two chaser radii, 0.15, and a margin).
const KEEP: f64 = 0.2;
/// A target slower than this stands: the ring has hemmed it in.
const STANDING: f64 = 0.05;
/// Stations stay this far inside the walls.
const WALL_MARGIN: f64 = 0.1;
/// Chasers steer around obstacles closer than this gap.
const OBSTACLE_GAP: f64 = 0.12;

/// A scripted team.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Policy {
    Still,
    Greedy,
    Encircle,
    Nearest,
    Gather,
    Wait,
}

impl From<crate::config::DemoPolicy> for Policy {
    /// The script a `train.demo_policy` names (every demonstrating script is one of these).
    fn from(d: crate::config::DemoPolicy) -> Policy {
        use crate::config::DemoPolicy as D;
        match d {
            D::Encircle => Policy::Encircle,
            D::Nearest => Policy::Nearest,
            D::Gather => Policy::Gather,
            D::Wait => Policy::Wait,
        }
    }
}

impl Policy {
    /// Parses `still`, `greedy`, `encircle`, `nearest`, `gather` or `wait`.
    pub fn parse(name: &str) -> Result<Policy> {
        match name {
            "still" => Ok(Policy::Still),
            "greedy" => Ok(Policy::Greedy),
            "encircle" => Ok(Policy::Encircle),
            "nearest" => Ok(Policy::Nearest),
            "gather" => Ok(Policy::Gather),
            "wait" => Ok(Policy::Wait),
            other => Err(Error::Input(format!(
                "--policy = {other} is not one of still, greedy, encircle, nearest, gather, wait"
            ))),
        }
    }

    /// Where each chaser heads now, and which one (if any) is closing in on the target.
    pub fn goals(self, sc: &Scenario) -> (Vec<DVec2>, Option<usize>) {
        let n = sc.world.target_index();
        match self {
            Policy::Still => (sc.world.chasers().iter().map(|m| m.pos).collect(), None),
            Policy::Greedy => (vec![sc.world.target().pos; n], None),
            Policy::Encircle => encircle_goals(sc),
            Policy::Gather => gather_goals(sc),
            Policy::Wait => wait_goals(sc),
            // The others' goal is where they stand: they brake and keep clear.
            Policy::Nearest => (
                sc.world.chasers().iter().map(|m| m.pos).collect(),
                Some(sc.world.nearest_chaser()),
            ),
        }
    }

    /// Every chaser's action for the scenario's current state.
    pub fn actions(self, sc: &Scenario) -> Vec<[f64; 2]> {
        let (goals, catcher) = self.goals(sc);
        if self == Policy::Still {
            // No turn, full brake: eq. 4's speed clamp holds it at 0.
            return vec![[0.0, -1.0]; goals.len()];
        }
        (0..goals.len())
            .map(|i| {
                let p = sc.world.movers[i].pos;
                if catcher == Some(i) && (self != Policy::Wait || released(sc, i)) {
                    return arrive(sc, i);
                }
                // `wait`'s chasers that stand turn to face the target, so that the turn they are
                // taught does not jump when they set off (tuning log "A catcher that waits").
                let to = if self == Policy::Wait && goals[i] == p {
                    sc.world.target().pos - p
                } else {
                    goals[i] - p
                };
                let mut dir = to.normalize_or_zero() + avoid_obstacles(sc, p);
                if let Some(k) = catcher {
                    // Holders keep clear of the catcher: eq. 15 fails if it overlaps a teammate.
                    let away = p - sc.world.movers[k].pos;
                    let gap = away.length();
                    if gap < KEEP {
                        dir += away.normalize_or_zero() * 2.0 * (1.0 - gap / KEEP);
                    }
                }
                let frac = if self == Policy::Greedy {
                    1.0
                } else {
                    // Slow down at the station, rather than orbit it.
                    braking_frac(sc, goals[i].distance(p))
                };
                sc.steer_mover(i, dir, frac)
            })
            .collect()
    }
}

/// The catcher's action: towards where the target will be after this step, at the speed that
/// lands on it. Eq. 15's window (centres within R_i - R_t = 0.025) is a quarter of a chaser's
/// step at full speed (0.1), so a chaser that runs through at full speed jumps over it.
fn arrive(sc: &Scenario, i: usize) -> [f64; 2] {
    let w = &sc.world;
    let t = *w.target();
    let dt = w.cfg.dt;
    let ahead = t.pos + DVec2::from_angle(t.heading) * t.speed * dt;
    let me = w.movers[i];
    let gap = ahead - me.pos;
    let d = gap.length();
    // Braking to land on it, and slower while it faces away (it turns on the spot rather than
    // orbiting the target).
    let facing = DVec2::from_angle(me.heading)
        .dot(gap.normalize_or_zero())
        .max(0.0);
    let frac = braking_frac(sc, d) * facing * facing;
    sc.steer_mover(i, gap, frac)
}

/// The fraction of top speed from which a chaser can still brake to a stop over `d`
/// (v^2 = 2 a d), and no more than covers `d` in one step.
fn braking_frac(sc: &Scenario, d: f64) -> f64 {
    let spec = sc.world.cfg.chaser;
    let brake = (2.0 * spec.accel * d).sqrt().min(d / sc.world.cfg.dt);
    (brake / spec.max_speed).min(1.0)
}

/// Where each chaser heads under `encircle`, and the catcher once the ring is formed.
fn encircle_goals(sc: &Scenario) -> (Vec<DVec2>, Option<usize>) {
    let w = &sc.world;
    let t = w.target().pos;
    let n = w.target_index();
    let c: Vec<DVec2> = w.chasers().iter().map(|m| m.pos).collect();
    let centroid = c.iter().copied().sum::<DVec2>() / n as f64;
    let escape = (t - centroid).try_normalize().unwrap_or(DVec2::X);
    let lim = w.cfg.arena_half - WALL_MARGIN;
    let stations = |radius: f64| -> Vec<DVec2> {
        (0..n)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / n as f64;
                let s = t + DVec2::from_angle(a).rotate(escape) * radius;
                s.clamp(DVec2::splat(-lim), DVec2::splat(lim))
            })
            .collect()
    };
    let ring = stations(RING);
    let order = best_assignment(&c, &ring);
    // The ring is formed when every chaser is at its station, or all are near, or the target
    // stands (an evading target stops only when it sees no way out).
    let formed = (0..n).all(|i| c[i].distance(ring[order[i]]) <= IN_PLACE)
        || c.iter().all(|p| p.distance(t) <= RING + IN_PLACE)
        || w.target().speed < STANDING;
    if !formed {
        return ((0..n).map(|i| ring[order[i]]).collect(), None);
    }
    // Closing: the nearest chaser goes for the target, the others hold the tighter ring.
    let hold = stations(HOLD);
    let catcher = w.nearest_chaser();
    (
        (0..n)
            .map(|i| if i == catcher { t } else { hold[order[i]] })
            .collect(),
        Some(catcher),
    )
}

/// `gather`: `nearest` until the catch is near, then the holders come in. The nearest chaser
/// goes in; the others stand where they are (the evading target flees whatever approaches, and
/// a holder that follows it drives it out of where the standing holders pen it) until the
/// catcher is within `GATHER_AT` of the target or the target stands, and then each comes
/// straight in from where it is to `GATHER` from the target, to be part of the catch.
fn gather_goals(sc: &Scenario) -> (Vec<DVec2>, Option<usize>) {
    let w = &sc.world;
    let t = w.target().pos;
    let catcher = w.nearest_chaser();
    let near = w.movers[catcher].pos.distance(t) <= GATHER_AT || w.target().speed < STANDING;
    let goals = w
        .chasers()
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let off = m.pos - t;
            if i == catcher {
                t
            } else if near && off.length() > GATHER {
                t + off.normalize_or_zero() * GATHER
            } else {
                m.pos
            }
        })
        .collect();
    (goals, Some(catcher))
}

/// `wait`: whether `catcher` may go in: a holder is within [`WAIT_IN`] of the target (the
/// catch will be the team's), or the episode is nearly over (its last [`WAIT_LAST`] steps; a
/// catcher that waited to the end would catch nothing).
fn released(sc: &Scenario, catcher: usize) -> bool {
    let w = &sc.world;
    let t = w.target().pos;
    let holder_in = w
        .chasers()
        .iter()
        .enumerate()
        .any(|(i, m)| i != catcher && m.pos.distance(t) <= WAIT_IN);
    holder_in || sc.t + WAIT_LAST >= sc.cfg.task.episode_len
}

/// `wait`: `gather`, but until [`released`] the catcher stands off at [`WAIT_AT`] from the
/// target instead of landing on it. It comes no nearer, and where it already is nearer it
/// stands where it is rather than backing off (on `fixed2` it starts at 0.25 from a target
/// hemmed in against the wall, and backing off lets it out).
fn wait_goals(sc: &Scenario) -> (Vec<DVec2>, Option<usize>) {
    let (mut goals, catcher) = gather_goals(sc);
    if let Some(k) = catcher.filter(|&k| !released(sc, k)) {
        let w = &sc.world;
        let t = w.target().pos;
        let p = w.movers[k].pos;
        goals[k] = if p.distance(t) > WAIT_AT {
            t + (p - t).normalize_or_zero() * WAIT_AT
        } else {
            p
        };
    }
    (goals, catcher)
}

/// The station of each chaser: the permutation with the shortest total way, the first such
/// in lexicographic order (at most 8! = 40,320 of them for 8 chasers).
fn best_assignment(c: &[DVec2], s: &[DVec2]) -> Vec<usize> {
    let n = c.len();
    let cost: Vec<f64> = (0..n * n).map(|k| c[k / n].distance(s[k % n])).collect();
    let total = |p: &[usize]| {
        p.iter()
            .enumerate()
            .map(|(i, &j)| cost[i * n + j])
            .sum::<f64>()
    };
    let mut p: Vec<usize> = (0..n).collect();
    let mut best = (total(&p), p.clone());
    while next_permutation(&mut p) {
        let t = total(&p);
        if t < best.0 {
            best = (t, p.clone());
        }
    }
    best.1
}

/// Steps `p` to the next permutation in lexicographic order; false after the last.
fn next_permutation(p: &mut [usize]) -> bool {
    let Some(i) = (1..p.len()).rev().find(|&i| p[i - 1] < p[i]) else {
        return false;
    };
    let j = (i..p.len())
        .rev()
        .find(|&j| p[j] > p[i - 1])
        .expect("p[i] is one");
    p.swap(i - 1, j);
    p[i..].reverse();
    true
}

/// A push away from obstacles nearer than [`OBSTACLE_GAP`], growing as the gap closes.
fn avoid_obstacles(sc: &Scenario, p: DVec2) -> DVec2 {
    let w = &sc.world;
    let reach = w.cfg.obstacle_radius + w.cfg.chaser.radius;
    w.obstacles
        .iter()
        .map(|o| {
            let d = p - *o;
            let gap = d.length() - reach;
            if gap < OBSTACLE_GAP {
                d.normalize_or_zero() * (1.0 - gap.max(0.0) / OBSTACLE_GAP) * 1.5
            } else {
                DVec2::ZERO
            }
        })
        .sum()
}
