//! The `paper` dynamics (eq. 4), the rewards r1-r4 and eq. 5's distance term, and the search
//! criteria (eq. 15), on constructed states with expectations computed by hand.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glam::DVec2;
use maddpg_e::config::{ChaserAction, Config, Criterion, TargetBehaviour};
use maddpg_e::rng::Rng;
use maddpg_e::scenario::{Scenario, StartState, StepOutcome};
use maddpg_e::world::{wrap_angle, World};

/// The target's index in the paper's world (3 chasers, then the target).
const TARGET: usize = 3;

const EPS: f64 = 1e-12;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

/// A scenario with a static target, far-away obstacles and chasers placed by the caller.
fn scene(
    chasers: [DVec2; 3],
    target: DVec2,
    obstacles: [DVec2; 2],
    criterion: Criterion,
) -> Scenario {
    let mut cfg = Config::default();
    cfg.task.target = TargetBehaviour::Static;
    cfg.task.criterion = criterion;
    let mut sc = Scenario::new(&cfg);
    sc.reset_to(
        &StartState {
            chasers: chasers.to_vec(),
            target,
            obstacles: obstacles.to_vec(),
        },
        &[0.0; 4],
    );
    sc
}

fn far_obstacles() -> [DVec2; 2] {
    [v(-0.6, -0.6), v(-0.6, 0.6)]
}

/// One still step of `scene` with far obstacles.
fn still_near(chasers: [DVec2; 3], target: DVec2, criterion: Criterion) -> StepOutcome {
    still(&mut scene(chasers, target, far_obstacles(), criterion))
}

fn still(sc: &mut Scenario) -> StepOutcome {
    sc.step(&[[0.0, 0.0]; 3], None, &mut Rng::new(0))
}

#[test]
fn eq4_turns_accelerates_and_moves_along_the_new_heading() {
    let mut w = World::new(Config::default().world);
    w.obstacles = far_obstacles().to_vec();
    w.place_mover(0, v(0.0, 0.0), 0.0, 0.0);
    w.step(&[[1.0, 1.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]);
    let m = w.movers[0];
    // alpha = 0 + 1 * 5 rad/s * 0.1 s = 0.5; v = 0 + 1 * 3 * 0.1 = 0.3;
    // p = 0.3 * 0.1 * (cos 0.5, sin 0.5) = (0.0263274769, 0.0143827662).
    assert!((m.heading - 0.5).abs() < EPS);
    assert!((m.speed - 0.3).abs() < EPS);
    assert!((m.pos.x - 0.026_327_476_856_711_18).abs() < 1e-12);
    assert!((m.pos.y - 0.014_382_766_158_126_083).abs() < 1e-12);
    assert!((m.vel.x - 0.3 * 0.5f64.cos()).abs() < EPS);
}

#[test]
fn eq4_clamps_speed_to_zero_and_max_and_wraps_heading() {
    let mut w = World::new(Config::default().world);
    w.obstacles = far_obstacles().to_vec();
    w.place_mover(0, v(-0.5, 0.0), 0.0, 0.0);
    // Full throttle: 0.3, 0.6, 0.9, then clamped at max_speed 1.0.
    for expect in [0.3, 0.6, 0.9, 1.0, 1.0] {
        w.step(&[[0.0, 1.0], [0.0; 2], [0.0; 2], [0.0; 2]]);
        assert!(
            (w.movers[0].speed - expect).abs() < 1e-12,
            "{}",
            w.movers[0].speed
        );
    }
    // Braking from 0.2 by 0.3 stops at 0, never reverses.
    w.place_mover(1, v(0.5, 0.0), 0.0, 0.2);
    w.step(&[[0.0; 2], [0.0, -1.0], [0.0; 2], [0.0; 2]]);
    assert_eq!(w.movers[1].speed, 0.0);
    // The target's own limits: 1.3 max speed, 4.0 accel, 6 rad/s.
    w.place_mover(TARGET, v(0.0, 0.5), 3.0, 1.25);
    w.step(&[[0.0; 2], [0.0; 2], [0.0; 2], [1.0, 1.0]]);
    assert!((w.movers[TARGET].speed - 1.3).abs() < EPS);
    // 3.0 + 0.6 = 3.6 wraps to 3.6 - 2 pi.
    let want = 3.6 - std::f64::consts::TAU;
    assert!((w.movers[TARGET].heading - want).abs() < 1e-12);
    assert!((wrap_angle(std::f64::consts::PI) - std::f64::consts::PI).abs() < EPS);
    assert!((wrap_angle(-std::f64::consts::PI) - std::f64::consts::PI).abs() < EPS);
}

#[test]
fn the_speed_action_asks_for_a_speed_that_eq4_reaches_at_its_own_rate() {
    let mut sc = scene(
        [v(-0.5, 0.0), v(0.0, -0.5), v(0.5, 0.0)],
        v(0.0, 0.5),
        far_obstacles(),
        Criterion::Contain,
    );
    sc.cfg.task.chaser_action = ChaserAction::Speed;
    let mut rng = Rng::new(0);
    // a1 = 0 asks chaser 0 for (0 + 1) / 2 * 1.0 = 0.5: eq. 4's 3.0 * 0.1 = 0.3 a step, then
    // 0.5; a1 = -1 asks chaser 1 for 0 (it is at rest); a1 = 1 asks chaser 2 for 1.0.
    for (want0, want2) in [(0.3, 0.3), (0.5, 0.6), (0.5, 0.9), (0.5, 1.0)] {
        sc.step(&[[0.0, 0.0], [0.0, -1.0], [0.0, 1.0]], None, &mut rng);
        let speed = |i: usize| sc.world.movers[i].speed;
        assert!((speed(0) - want0).abs() < 1e-12, "{}", speed(0));
        assert_eq!(speed(1), 0.0);
        assert!((speed(2) - want2).abs() < 1e-12, "{}", speed(2));
    }
    // From 0.5, a1 = -0.6 asks for 0.2: one step of -0.3.
    sc.step(&[[0.0, -0.6], [0.0, -1.0], [0.0, 1.0]], None, &mut rng);
    assert!((sc.world.movers[0].speed - 0.2).abs() < 1e-12);
}

#[test]
fn a_negative_min_speed_lets_a_chaser_reverse_down_to_it() {
    let mut cfg = Config::default().world;
    cfg.chaser.min_speed = -0.5;
    let mut w = World::new(cfg);
    w.obstacles = far_obstacles().to_vec();
    w.place_mover(0, v(0.0, 0.0), 0.0, 0.0);
    // Full brake from rest: v = 0 - 3 * 0.1 = -0.3, p = -0.3 * 0.1 (1, 0); then -0.5 (clamped).
    w.step(&[[0.0, -1.0], [0.0; 2], [0.0; 2], [0.0; 2]]);
    assert!((w.movers[0].speed + 0.3).abs() < EPS);
    assert!((w.movers[0].pos.x + 0.03).abs() < EPS);
    assert!((w.movers[0].vel.x + 0.3).abs() < EPS);
    w.step(&[[0.0, -1.0], [0.0; 2], [0.0; 2], [0.0; 2]]);
    assert!((w.movers[0].speed + 0.5).abs() < EPS);
    assert!((w.movers[0].pos.x + 0.08).abs() < EPS);
    // The target keeps SPEC's clamp at 0.
    w.place_mover(TARGET, v(0.0, 0.5), 0.0, 0.0);
    w.step(&[[0.0; 2], [0.0; 2], [0.0; 2], [0.0, -1.0]]);
    assert_eq!(w.movers[TARGET].speed, 0.0);
    // Below -max_speed is refused in words.
    let mut bad = Config::default();
    bad.world.chaser.min_speed = -1.5;
    let err = bad.validate().unwrap_err().to_string();
    assert!(
        err.contains("world.chaser.min_speed = -1.5 is outside [-1, 0]"),
        "{err}"
    );
}

#[test]
fn obstacles_are_solid_and_cost_r2() {
    // Chaser 0 at the origin heading +x at full speed; an obstacle centred at (0.3, 0).
    let mut sc = scene(
        [v(0.0, 0.0), v(0.0, 0.6), v(0.0, -0.6)],
        v(-0.5, 0.0),
        [v(0.3, 0.0), v(-0.6, 0.6)],
        Criterion::Contain,
    );
    sc.world.place_mover(0, v(0.0, 0.0), 0.0, 1.0);
    let out = still(&mut sc);
    // It would reach (0.1, 0), 0.2 from the centre; 0.075 + 0.2 = 0.275 is the surface.
    let p = sc.world.movers[0].pos;
    assert!((p.x - 0.025).abs() < 1e-12 && p.y.abs() < 1e-12, "{p}");
    assert_eq!(out.rewards[0].obstacle, -2.0);
    assert!(out.fear[0]);
    assert_eq!(out.rewards[1].obstacle, 0.0);
    assert!(!out.fear[1]);
}

#[test]
fn walls_are_solid_and_r4_charges_the_bound() {
    let mut sc = scene(
        [v(0.9, 0.0), v(0.0, 0.5), v(0.0, -0.5)],
        v(-0.5, 0.0),
        far_obstacles(),
        Criterion::Contain,
    );
    sc.world.place_mover(0, v(0.9, 0.0), 0.0, 1.0);
    let out = still(&mut sc);
    // 0.9 + 0.1 = 1.0 overlaps the wall; the disc stops at 1 - 0.075 = 0.925.
    assert!((sc.world.movers[0].pos.x - 0.925).abs() < 1e-12);
    // r4 = -10 (0.925 - 0.9) = -0.25
    assert!((out.rewards[0].bound + 0.25).abs() < 1e-12);
    assert!(out.fear[0]);
    // Just inside 0.9: no r4.
    assert_eq!(out.rewards[1].bound, 0.0);
}

#[test]
fn r3_penalises_each_overlapping_pair_by_inverse_distance() {
    // 0 at the origin, 1 at (0.1, 0), 2 at (0, 0.05): all within 2 * 0.075 = 0.15 of each other.
    let mut sc = scene(
        [v(0.0, 0.0), v(0.1, 0.0), v(0.0, 0.05)],
        v(-0.5, -0.3),
        far_obstacles(),
        Criterion::Contain,
    );
    let out = still(&mut sc);
    // chaser 0: -0.1 (1/0.1 + 1/0.05) = -3
    assert!((out.rewards[0].crowd + 3.0).abs() < 1e-12);
    // chaser 1: -0.1 (1/0.1 + 1/sqrt(0.0125)) = -1 - 0.894427191 = -1.894427191
    assert!((out.rewards[1].crowd + 1.894_427_190_999_916).abs() < 1e-12);
    // chaser 2: -0.1 (1/0.05 + 1/sqrt(0.0125)) = -2.894427191
    assert!((out.rewards[2].crowd + 2.894_427_190_999_916).abs() < 1e-12);
    assert!(out.fear[..3].iter().all(|&f| f));
    // Coincident centres stay finite: 1 / max(0, 0.01) = 100, times lambda 0.1 = 10 per pair.
    let mut sc = scene(
        [v(0.3, 0.3), v(0.3, 0.3), v(-0.3, 0.0)],
        v(-0.5, -0.3),
        far_obstacles(),
        Criterion::Contain,
    );
    let out = still(&mut sc);
    assert!((out.rewards[0].crowd + 10.0).abs() < 1e-12);
    assert_eq!(out.rewards[2].crowd, 0.0);
}

#[test]
fn eq5_distance_term_and_extrinsic_sum() {
    let mut sc = scene(
        [v(0.3, 0.4), v(0.0, 0.5), v(0.0, -0.5)],
        v(0.0, 0.0),
        far_obstacles(),
        Criterion::Contain,
    );
    let out = still(&mut sc);
    // d_0 = |(0.3, 0.4)| = 0.5, so -0.1 d = -0.05; nothing else applies.
    assert!((out.rewards[0].distance + 0.05).abs() < 1e-12);
    assert_eq!(out.rewards[0].env(), 0.0);
    assert!((out.rewards[0].extrinsic() + 0.05).abs() < 1e-12);
}

#[test]
fn eq15_contain_needs_the_target_inside_and_no_overlap() {
    let target = v(0.5, 0.0);
    // 0.02 from the target: inside, since 0.02 <= 0.075 - 0.05 = 0.025.
    let mut sc = scene(
        [v(0.52, 0.0), v(0.0, 0.5), v(0.0, -0.5)],
        target,
        far_obstacles(),
        Criterion::Contain,
    );
    let out = still(&mut sc);
    assert_eq!(out.searched[..3], [true, false, false]);
    assert_eq!(out.rewards[0].search, 10.0);
    assert!(out.terminated && !out.truncated);
    // 0.03 away: not contained, but touching (0.03 <= 0.125).
    let chasers = [v(0.53, 0.0), v(0.0, 0.5), v(0.0, -0.5)];
    let out = still_near(chasers, target, Criterion::Contain);
    assert_eq!(out.searched[..3], [false; 3]);
    assert!(!out.terminated);
    let out = still_near(chasers, target, Criterion::Touch);
    assert_eq!(out.searched[..3], [true, false, false]);
    // Touch ends at 0.125: 0.13 away is no success.
    let chasers = [v(0.63, 0.0), v(0.0, 0.5), v(0.0, -0.5)];
    let out = still_near(chasers, target, Criterion::Touch);
    assert_eq!(out.searched[..3], [false; 3]);
    // Contained, but overlapping chaser 1 (0.1 apart < 0.15): eq. 15 fails.
    let chasers = [v(0.52, 0.0), v(0.52, 0.1), v(0.0, -0.5)];
    let out = still_near(chasers, target, Criterion::Contain);
    assert_eq!(out.searched[..3], [false; 3]);
}

#[test]
fn swept_takes_eq15_at_the_closest_approach_during_the_step() {
    // Chaser 0 at full speed, heading along +x, 0.06 behind the target's centre and 0.01 to
    // its side: one step carries it to 0.04 beyond, through eq. 15's window (0.025) but out of it
    // at both ends of the step.
    let target = v(0.5, 0.0);
    let run = |swept: bool| {
        let mut sc = scene(
            [v(0.44, 0.01), v(0.0, 0.5), v(0.0, -0.5)],
            target,
            far_obstacles(),
            Criterion::Contain,
        );
        sc.cfg.task.swept = swept;
        sc.world.movers[0].speed = 1.0;
        sc.step(&[[0.0, 0.0]; 3], None, &mut Rng::new(0))
    };
    let (end, swept) = (run(false), run(true));
    assert!((end.distance[0] - (0.04f64.powi(2) + 0.01f64.powi(2)).sqrt()).abs() < EPS);
    assert!(!end.searched[0] && !end.terminated);
    assert!(swept.searched[0] && swept.terminated);
    // The reward's distance term is the step end's either way.
    assert_eq!(end.rewards[0].distance, swept.rewards[0].distance);
    assert_eq!(swept.rewards[0].search, 10.0);
}

#[test]
fn truncated_at_t_steps_without_success_and_never_both() {
    let mut sc = scene(
        [v(-0.5, 0.5), v(0.0, 0.5), v(0.0, -0.5)],
        v(0.5, 0.0),
        far_obstacles(),
        Criterion::Contain,
    );
    for t in 1..=50 {
        let out = still(&mut sc);
        assert!(!out.terminated);
        assert_eq!(out.truncated, t == 50, "step {t}");
    }
    assert_eq!(sc.tally.steps, 50);
    assert_eq!(sc.tally.success_step, None);
}

#[test]
fn episode_tally_gives_the_emotion_counts() {
    // Chaser 0 contains the target; 1 and 2 overlap each other (fear) and are sad.
    let mut sc = scene(
        [v(0.52, 0.0), v(-0.3, 0.3), v(-0.3, 0.4)],
        v(0.5, 0.0),
        far_obstacles(),
        Criterion::Contain,
    );
    let out = still(&mut sc);
    let k = sc.tally.counts();
    assert_eq!((k.k_joy, k.k_sad, k.k_fear), (1, 2, 2));
    // r_sad: the sad chasers' mean -0.1 d over one step.
    let d1 = v(-0.3, 0.3).distance(v(0.5, 0.0));
    let d2 = v(-0.3, 0.4).distance(v(0.5, 0.0));
    assert!((k.r_sad - (-0.1 * d1 - 0.1 * d2) / 2.0).abs() < 1e-12);
    assert_eq!(sc.tally.success_step, Some(1));
    assert_eq!(sc.tally.collisions, 2);
    assert!(out.terminated);
}

#[test]
fn the_tally_keeps_the_closest_approach_and_the_blocked_steps() {
    // Chaser 0 sits on the target (0.01 off: inside eq. 15's 0.025 window) but chaser 1 is 0.1
    // from it (< 0.15, the discs overlap): no search, one blocked chaser-step; the closest
    // approach is 0.01. Under `touch` the same state is a search, and nothing is blocked.
    let chasers = [v(0.01, 0.0), v(0.11, 0.0), v(0.0, -0.6)];
    let mut sc = scene(chasers, v(0.0, 0.0), far_obstacles(), Criterion::Contain);
    let out = still(&mut sc);
    assert!(!out.terminated);
    assert_eq!(out.blocked[..3], [true, false, false]);
    assert_eq!(sc.tally.blocked, 1);
    assert!(
        (sc.tally.closest - 0.01).abs() < 1e-12,
        "{}",
        sc.tally.closest
    );
    let out = still_near(chasers, v(0.0, 0.0), Criterion::Touch);
    assert!(out.terminated);
    assert_eq!(out.blocked[..3], [false; 3]);
}
