//! The scripted reference teams on constructed states, worked out by hand, and their
//! evaluation. Runs natively and under `wasm-pack test --node`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glam::DVec2;
use maddpg_e::config::{ChaserAction, Config, Criterion, Start, TargetBehaviour};
use maddpg_e::evaluate::evaluate;
use maddpg_e::scenario::{Scenario, StartState};
use maddpg_e::scripted::Policy;

fn at(chasers: [DVec2; 3], target: DVec2, headings: [f64; 4]) -> Scenario {
    let mut cfg = Config::default();
    cfg.task.target = TargetBehaviour::Static;
    let mut sc = Scenario::new(&cfg);
    // Obstacles far in a corner, out of the way.
    let start = StartState {
        chasers: chasers.to_vec(),
        target,
        obstacles: vec![DVec2::new(-0.8, -0.8), DVec2::new(0.8, -0.8)],
    };
    sc.reset_to(&start, &headings);
    sc
}

#[test]
fn greedy_turns_each_chaser_towards_the_target_at_full_throttle() {
    let v = DVec2::new;
    // Chaser 0 faces the target (east of it), chaser 1 has it 90 degrees to its left, chaser 2
    // behind it. Eq. 4: a turn of a0 * 5 rad/s * 0.1 s, so 90 degrees needs a0 = pi/2 / 0.5 > 1.
    let sc = at(
        [v(-0.5, 0.0), v(0.0, -0.5), v(0.5, 0.0)],
        v(0.0, 0.0),
        [0.0; 4],
    );
    let a = Policy::Greedy.actions(&sc);
    assert_eq!(a[0], [0.0, 1.0]);
    assert_eq!(a[1], [1.0, 1.0]);
    assert_eq!(a[2][0].abs(), 1.0); // the target is behind: turn at full rate, either way
    assert_eq!(a[2][1], 1.0);
}

/// Chasers west of the target: its escape side is east (+x). The target runs (a standing
/// target counts as hemmed in: see `encircle_goes_in_on_a_standing_target_though_off_station`).
fn west_of_a_running_target() -> Scenario {
    let v = DVec2::new;
    let mut sc = at(
        [v(-0.6, 0.2), v(-0.6, -0.2), v(-0.7, 0.0)],
        v(0.0, 0.0),
        [0.0; 4],
    );
    sc.world.movers[3].speed = 1.0;
    sc
}

#[test]
fn encircle_stations_are_a_ring_with_one_on_the_escape_side_assigned_by_shortest_way() {
    let sc = west_of_a_running_target();
    let (goals, catcher) = Policy::Encircle.goals(&sc);
    assert_eq!(catcher, None, "the ring is not formed yet");
    for g in &goals {
        assert!((g.length() - 0.35).abs() < 1e-12, "radius 0.35: {g}");
    }
    let mut angles: Vec<f64> = goals
        .iter()
        .map(|g| g.y.atan2(g.x).to_degrees().round())
        .collect();
    angles.sort_by(f64::total_cmp);
    assert_eq!(angles, vec![-120.0, 0.0, 120.0]);
    // The shortest total way: the upper chaser to +120, the lower to -120, the far one east.
    assert_eq!(goals[0].y.atan2(goals[0].x).to_degrees().round(), 120.0);
    assert_eq!(goals[1].y.atan2(goals[1].x).to_degrees().round(), -120.0);
    assert_eq!(goals[2].y.atan2(goals[2].x).to_degrees().round(), 0.0);
}

#[test]
fn encircle_closes_in_with_one_catcher_once_the_ring_is_formed() {
    let v = DVec2::new;
    let ring = |deg: f64| DVec2::from_angle(deg.to_radians()) * 0.35;
    // Chasers on their stations (centroid at the target: the escape side defaults to +x).
    let mut sc = at(
        [ring(0.0) * 0.9, ring(120.0), ring(-120.0)],
        v(0.0, 0.0),
        [0.0; 4],
    );
    sc.world.movers[3].speed = 1.0;
    let (goals, catcher) = Policy::Encircle.goals(&sc);
    assert_eq!(catcher, Some(0), "the nearest chaser goes in");
    assert_eq!(goals[0], v(0.0, 0.0));
    for g in &goals[1..] {
        assert!(
            (g.length() - 0.25).abs() < 1e-12,
            "the others hold the tighter ring: {g}"
        );
    }
}

#[test]
fn encircle_goes_in_on_a_standing_target_though_off_station() {
    // The evading target stops only when it sees no way out: the nearest chaser then goes in
    // at once, the others take the holding ring.
    let v = DVec2::new;
    let sc = at(
        [v(-0.6, 0.2), v(-0.6, -0.2), v(-0.2, 0.0)],
        v(0.0, 0.0),
        [0.0; 4],
    );
    let (goals, catcher) = Policy::Encircle.goals(&sc);
    assert_eq!(catcher, Some(2));
    assert_eq!(goals[2], v(0.0, 0.0));
}

#[test]
fn encircle_brakes_to_land_on_the_target() {
    // The catcher, 0.05 short of a standing target and facing it at full speed, slows down:
    // from 1.0 it can brake to a stop over 0.05 only at sqrt(2 * 3 * 0.05) = 0.55 or less, and
    // covers 0.05 in one step at 0.5; eq. 4 gives dv = (0.5 - 1.0) / (3 * 0.1) < -1: full brake.
    let v = DVec2::new;
    let mut sc = at(
        [v(-0.05, 0.0), v(0.0, 0.25), v(0.0, -0.25)],
        v(0.0, 0.0),
        [0.0; 4],
    );
    sc.world.movers[0].speed = 1.0;
    let a = Policy::Encircle.actions(&sc);
    assert_eq!(a[0], [0.0, -1.0]);
}

#[test]
fn nearest_sends_the_nearest_chaser_and_the_others_stand() {
    // Chaser 1 is nearest: it is the catcher; the two others stand (goal: where they are).
    let v = DVec2::new;
    let sc = at(
        [v(-0.6, 0.0), v(0.2, 0.0), v(0.0, -0.7)],
        v(0.5, 0.0),
        [0.0; 4],
    );
    let (goals, catcher) = Policy::Nearest.goals(&sc);
    assert_eq!(catcher, Some(1));
    assert_eq!(goals[0], sc.world.movers[0].pos);
    assert_eq!(goals[2], sc.world.movers[2].pos);
    // At rest with the goal where they stand, the holders ask for no speed; the catcher does.
    let a = Policy::Nearest.actions(&sc);
    assert!(a[0][1] <= 0.0 && a[2][1] <= 0.0, "{a:?}");
    assert!(a[1][1] > 0.0, "the catcher moves: {:?}", a[1]);
}

/// A running target at (0.5, 0), its nearest chaser (1) 0.5 west of it, the others 1.1 west
/// and 0.7 south.
fn catcher_west_of_a_running_target() -> Scenario {
    let v = DVec2::new;
    let mut sc = at(
        [v(-0.6, 0.0), v(0.0, 0.0), v(0.5, -0.7)],
        v(0.5, 0.0),
        [0.0; 4],
    );
    sc.world.movers[3].speed = 1.0;
    sc
}

#[test]
fn gather_holds_like_nearest_until_the_catcher_is_near_then_comes_in_to_0_27() {
    let v = DVec2::new;
    // A running target 0.5 from its nearest chaser (1): the others stand, as under nearest.
    let mut sc = catcher_west_of_a_running_target();
    let ((g, gc), (n, nc)) = (Policy::Gather.goals(&sc), Policy::Nearest.goals(&sc));
    assert_eq!((gc, g[0], g[2]), (nc, n[0], n[2]));
    // The catcher within 0.3 (at 0.25): chaser 0 (1.1 west) heads for 0.27 west of the target,
    // chaser 2 (0.7 south) for 0.27 south of it, each along its own bearing.
    sc.world.movers[1].pos = v(0.25, 0.0);
    let (goals, catcher) = Policy::Gather.goals(&sc);
    assert_eq!(catcher, Some(1));
    assert!(goals[0].distance(v(0.23, 0.0)) < 1e-12, "{:?}", goals[0]);
    assert!(goals[2].distance(v(0.5, -0.27)) < 1e-12, "{:?}", goals[2]);
    assert_eq!(goals[1], v(0.5, 0.0));
    // A standing target brings them in too, the catcher 0.5 away.
    sc.world.movers[1].pos = v(0.0, 0.0);
    sc.world.movers[3].speed = 0.0;
    let (goals, _) = Policy::Gather.goals(&sc);
    assert!(goals[0].distance(v(0.23, 0.0)) < 1e-12, "{:?}", goals[0]);
    assert!(goals[2].distance(v(0.5, -0.27)) < 1e-12, "{:?}", goals[2]);
    // A holder already inside 0.27 (chaser 2 at 0.25, the catcher at 0.2) stays where it is.
    sc.world.movers[1].pos = v(0.3, 0.0);
    sc.world.movers[2].pos = v(0.5, -0.25);
    let (goals, catcher) = Policy::Gather.goals(&sc);
    assert_eq!((catcher, goals[2]), (Some(1), v(0.5, -0.25)));
}

#[test]
fn wait_stands_the_catcher_off_at_0_3_until_a_holder_is_within_0_28() {
    let v = DVec2::new;
    // The catcher (1) 0.5 west of a running target, the holders far: it heads for 0.3 west
    // of the target, not for the target; the holders do as under gather (they stand).
    let mut sc = catcher_west_of_a_running_target();
    let ((w, wc), (g, gc)) = (Policy::Wait.goals(&sc), Policy::Gather.goals(&sc));
    assert_eq!((wc, w[0], w[2]), (gc, g[0], g[2]));
    assert_eq!(wc, Some(1));
    assert!(w[1].distance(v(0.2, 0.0)) < 1e-12, "{:?}", w[1]);
    // Nearer than 0.3 (at 0.25) it stands where it is rather than backing off; the holders
    // start in (gather's catcher is within 0.3).
    sc.world.movers[1].pos = v(0.25, 0.0);
    let (w, _) = Policy::Wait.goals(&sc);
    assert_eq!(w[1], v(0.25, 0.0));
    assert!(w[2].distance(v(0.5, -0.27)) < 1e-12, "{:?}", w[2]);
    assert_ne!(Policy::Wait.actions(&sc)[1], Policy::Gather.actions(&sc)[1]);
    // Standing, it turns to face the target: facing north with the target east, a right turn
    // of 90 degrees at full rate (eq. 4: 5 rad/s * 0.1 s a step), at the speed of a chaser that
    // brakes (the same as nearest's standing holders, which do not turn).
    sc.world.movers[1].heading = std::f64::consts::FRAC_PI_2;
    let (a, n) = (Policy::Wait.actions(&sc), Policy::Nearest.actions(&sc));
    assert_eq!(a[1][0], -1.0);
    assert_eq!(n[0], [0.0, n[0][1]]);
    assert_eq!(a[1][1], n[0][1]);
    sc.world.movers[1].heading = 0.0;
    // A holder at 0.29 does not release it; within 0.28 one does: then wait is gather, actions and
    // all (the catcher lands).
    sc.world.movers[2].pos = v(0.5, -0.29);
    assert_eq!(Policy::Wait.goals(&sc).0[1], v(0.25, 0.0));
    sc.world.movers[2].pos = v(0.5, -0.279);
    assert_eq!(Policy::Wait.goals(&sc), Policy::Gather.goals(&sc));
    assert_eq!(Policy::Wait.actions(&sc), Policy::Gather.actions(&sc));
    // Over the episode's last 5 steps (45 of 50) it goes in whatever the holders do.
    sc.world.movers[2].pos = v(0.5, -0.7);
    sc.t = 44;
    assert_eq!(Policy::Wait.goals(&sc).0[1], v(0.25, 0.0));
    sc.t = 45;
    assert_eq!(Policy::Wait.goals(&sc).0[1], v(0.5, 0.0));
    assert_eq!(Policy::Wait.actions(&sc), Policy::Gather.actions(&sc));
}

#[test]
fn wait_makes_the_team_catch_fixed2_where_gather_catches_alone() {
    // fixed2 on the browser preset with MPE's radii, the geometry the script's distances were
    // set for (docs/DESIGN.md, "The opt-in teacher"): chaser 0 starts 0.25 from a target against
    // the wall and rushes it alone under gather; under wait it stands until a holder is in, and
    // every catch is the team's (two chasers within 0.3).
    let mut cfg = Config::preset("browser").unwrap();
    cfg.task.start = Start::Fixed2;
    (cfg.world.chaser.radius, cfg.world.target.radius) = (0.075, 0.05);
    cfg.world.obstacle_radius = 0.2;
    let run = |p: Policy| evaluate(&cfg, 10, 3, false, |sc, _| Ok(p.actions(sc))).unwrap();
    let (g, w) = (run(Policy::Gather), run(Policy::Wait));
    assert_eq!((g.successes, g.team_catches), (10, 0));
    assert_eq!((w.successes, w.team_catches), (10, 10));
    assert!(w.mean_search_time > g.mean_search_time);
}

#[test]
fn a_still_team_stands_and_earns_its_distance_terms_by_hand() {
    // fixed1, a target at rest at (0, 0.1): the chasers stand 0.6325, 0.4 and 0.5831 from it
    // (|(-0.6, 0.2)|, |(0, 0.4)|, |(0.5, -0.3)|), overlap nothing and keep off the bound, so
    // each of the 50 steps is worth -0.1 times their mean distance.
    let mut cfg = Config::preset("touch").unwrap();
    cfg.task.start = Start::Fixed1;
    cfg.task.target = TargetBehaviour::Static;
    let d = [0.4f64.hypot(0.0), 0.6f64.hypot(0.2), 0.5f64.hypot(0.3)];
    let want = 50.0 * -0.1 * d.iter().sum::<f64>() / 3.0;
    let ev = evaluate(&cfg, 3, 1, false, |sc, _| Ok(Policy::Still.actions(sc))).unwrap();
    assert_eq!(ev.successes, 0);
    assert!(
        (ev.mean_return - want).abs() < 1e-9,
        "{} != {want}",
        ev.mean_return
    );
    assert!((want + 2.6926).abs() < 1e-4, "{want}");
    // Term by term: all of it is the distance term.
    let p = ev.mean_parts;
    assert!((p.distance - want).abs() < 1e-9, "{p:?}");
    assert_eq!(
        (p.search, p.obstacle, p.crowd, p.bound),
        (0.0, 0.0, 0.0, 0.0)
    );
}

#[test]
fn the_return_terms_add_up_and_r2_counts_the_obstacle_contacts() {
    // The nearest team on random starts touches obstacles on the way in. Replay the same
    // episodes here and count chaser-steps in obstacle contact from the world itself: r2's
    // term must be -2 times that count per chaser and episode.
    let mut cfg = Config::preset("touch").unwrap();
    cfg.task.start = Start::Random;
    let (episodes, seed) = (20, 3);
    let ev = evaluate(&cfg, episodes, seed, false, |sc, _| {
        Ok(Policy::Nearest.actions(sc))
    })
    .unwrap();
    let mut rng = maddpg_e::rng::Rng::new(seed);
    let mut sc = Scenario::new(&cfg);
    let mut contacts = 0usize;
    for _ in 0..episodes {
        sc.reset(&mut rng);
        loop {
            let a = Policy::Nearest.actions(&sc);
            let out = sc.step(&a, None, &mut rng);
            contacts += sc.world.contacts.obstacle[..3]
                .iter()
                .filter(|&&c| c)
                .count();
            if out.terminated || out.truncated {
                break;
            }
        }
    }
    assert!(
        contacts > 0,
        "these starts should bring a chaser against an obstacle"
    );
    let want = -2.0 * contacts as f64 / (3 * episodes) as f64;
    let p = ev.mean_parts;
    assert!((p.obstacle - want).abs() < 1e-9, "{} != {want}", p.obstacle);
    let sum = p.distance + p.search + p.obstacle + p.crowd + p.bound;
    assert!(
        (sum - ev.mean_return).abs() < 1e-9,
        "{sum} != {}",
        ev.mean_return
    );
    assert!(p.search > 0.0, "the nearest team catches some: {p:?}");
}

#[test]
fn unknown_policies_are_refused_by_name() {
    let err = Policy::parse("swarm").unwrap_err().to_string();
    assert!(
        err.contains(
            "--policy = swarm is not one of still, greedy, encircle, nearest, gather, wait"
        ),
        "{err}"
    );
}

#[test]
fn greedy_rushes_fixed1_under_touch_and_the_evaluation_counts_team_catches() {
    // The rush the task issue describes, on the target as it was before the task's calibration
    // (the `touch` preset's): chaser 2 starts 0.4 from a target at rest and touches
    // it before the target is up to speed, in every episode (fixed starts, seeded noise).
    let mut cfg = Config::preset("touch").unwrap();
    cfg.task.start = Start::Fixed1;
    cfg.task.criterion = Criterion::Touch;
    let ev = evaluate(&cfg, 10, 3, false, |sc, _| Ok(Policy::Greedy.actions(sc))).unwrap();
    assert_eq!(ev.successes, 10);
    assert!(ev.mean_search_time <= 1.0, "{}", ev.mean_search_time);
    assert!(ev.team_catches <= ev.successes);
}

#[cfg(not(target_arch = "wasm32"))] // 18,000 episodes: natively only
#[test]
fn the_calibrated_task_defeats_greedy_and_not_encircle() {
    // The calibration's goal (README, "A task that needs the team"), measured as in the README's
    // table (seeds 1-3, 1,000 episodes each, pooled): under eq. 15 the greedy team succeeds in
    // at most 20 % of episodes on every start, the encircling script in at least 60 %. (That
    // goal does not make the task need the team: the `nearest` script, one chaser going in while the others stand,
    // does about as well as `encircle`; README, the same section.)
    for start in [Start::Fixed1, Start::Fixed2, Start::Random] {
        let mut cfg = Config::default();
        cfg.task.start = start;
        cfg.task.criterion = Criterion::Contain;
        let rate = |p: Policy| {
            let caught: usize = (1..=3)
                .map(|seed| {
                    evaluate(&cfg, 1000, seed, false, |sc, _| Ok(p.actions(sc)))
                        .unwrap()
                        .successes
                })
                .sum();
            caught as f64 / 3000.0
        };
        let (greedy, encircle) = (rate(Policy::Greedy), rate(Policy::Encircle));
        assert!(greedy <= 0.2, "{start:?}: greedy {greedy}");
        assert!(encircle >= 0.6, "{start:?}: encircle {encircle}");
    }
}

#[test]
fn the_scripts_play_the_same_under_either_chaser_action() {
    // The scripts steer by a wanted speed: under `task.chaser_action = speed` they send it as
    // a1 and the servo turns it into the acceleration they sent before, so that every step,
    // and the demonstrations the learners imitate, are the same.
    let mut cfg = Config::default();
    cfg.task.start = Start::Random;
    for p in [Policy::Encircle, Policy::Greedy] {
        let frames = |cfg: &Config| {
            evaluate(cfg, 3, 5, true, |sc, _| Ok(p.actions(sc)))
                .unwrap()
                .frames
        };
        let accel = frames(&cfg);
        let mut speed_cfg = cfg.clone();
        speed_cfg.task.chaser_action = ChaserAction::Speed;
        let speed = frames(&speed_cfg);
        assert_eq!(accel.len(), speed.len());
        for (k, (a, b)) in accel.iter().zip(&speed).enumerate() {
            assert!((a - b).abs() < 1e-5, "{p:?}, value {k}: {a} != {b}");
        }
    }
}

/// The target in the north-east corner, running north-east at 1.0, with chaser 0 at 0.35 from
/// it (inside `clearance`, 0.4) and `second` the other chasers' places: every heading either
/// meets a wall within the look-ahead (0.5) or passes chaser 0 closer than 0.4, so it has no
/// way out. Returns the target's speed after one step of standing chasers (no turn brake).
fn hemmed_in_corner(hemmed_by: usize, second: DVec2) -> f64 {
    let v = DVec2::new;
    let mut cfg = Config::default();
    cfg.task.evade.hemmed_by = hemmed_by;
    cfg.task.evade.turn_brake = 0.0; // its way out is behind it: no slowing to turn back
    let mut sc = Scenario::new(&cfg);
    let start = StartState {
        chasers: vec![v(0.6, 0.6), second, v(-0.8, 0.8)],
        target: v(0.85, 0.85),
        obstacles: vec![v(-0.8, -0.8), v(0.8, -0.8)],
    };
    sc.reset_to(&start, &[0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_4]);
    sc.world.movers[3].speed = 1.0;
    let mut rng = maddpg_e::rng::Rng::new(1);
    sc.step(&[[0.0, -1.0]; 3], None, &mut rng);
    sc.world.movers[3].speed
}

#[test]
fn a_hemmed_in_target_stands_and_with_hemmed_by_only_before_that_many_chasers() {
    let v = DVec2::new;
    let far = v(-0.8, 0.5);
    // The calibration's target (hemmed_by 0) brakes with one chaser near: eq. 4's speed change
    // of -4 per s^2 for 0.1 s.
    assert!((hemmed_in_corner(0, far) - 0.6).abs() < 1e-9);
    // hemmed_by 2: one chaser does not hem it in, so it runs (speeds up towards 1.3).
    assert!(hemmed_in_corner(2, far) > 1.0);
    // A second chaser within 0.4 (0.35 south of the target) does, and it brakes again.
    assert!((hemmed_in_corner(2, v(0.85, 0.5)) - 0.6).abs() < 1e-9);
}
