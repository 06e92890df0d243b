//! The scripted reference teams on constructed states, worked out by hand, and their
//! evaluation. Runs natively and under `wasm-pack test --node`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glam::DVec2;
use maddpg_e::config::{Config, Criterion, Start, TargetBehaviour};
use maddpg_e::evaluate::evaluate;
use maddpg_e::scenario::{Scenario, StartState};
use maddpg_e::scripted::Policy;

fn at(chasers: [DVec2; 3], target: DVec2, headings: [f64; 4]) -> Scenario {
    let mut cfg = Config::default();
    cfg.task.target = TargetBehaviour::Static;
    let mut sc = Scenario::new(&cfg);
    // Obstacles far in a corner, out of the way.
    let start = StartState {
        chasers,
        target,
        obstacles: [DVec2::new(-0.8, -0.8), DVec2::new(0.8, -0.8)],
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

#[test]
fn encircle_stations_are_a_ring_with_one_on_the_escape_side_assigned_by_shortest_way() {
    let v = DVec2::new;
    // Chasers west of the target: its escape side is east (+x).
    let sc = at(
        [v(-0.6, 0.2), v(-0.6, -0.2), v(-0.7, 0.0)],
        v(0.0, 0.0),
        [0.0; 4],
    );
    let (goals, catcher) = Policy::Encircle.goals(&sc);
    assert_eq!(catcher, None, "the ring is not formed yet");
    for g in &goals {
        assert!((g.length() - 0.3).abs() < 1e-12, "radius 0.3: {g}");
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
    let ring = |deg: f64| DVec2::from_angle(deg.to_radians()) * 0.3;
    // Chasers on their stations (centroid at the target: the escape side defaults to +x).
    let sc = at(
        [ring(0.0) * 0.9, ring(120.0), ring(-120.0)],
        v(0.0, 0.0),
        [0.0; 4],
    );
    let (goals, catcher) = Policy::Encircle.goals(&sc);
    assert_eq!(catcher, Some(0), "the nearest chaser goes in");
    assert_eq!(goals[0], v(0.0, 0.0));
    for g in &goals[1..] {
        assert!(
            (g.length() - 0.22).abs() < 1e-12,
            "the others hold the tighter ring: {g}"
        );
    }
}

#[test]
fn unknown_policies_are_refused_by_name() {
    let err = Policy::parse("rush").unwrap_err().to_string();
    assert!(
        err.contains("--policy = rush is not one of greedy, encircle"),
        "{err}"
    );
}

#[test]
fn greedy_rushes_fixed1_under_touch_and_the_evaluation_counts_team_catches() {
    // The rush the task issue describes: chaser 2 starts 0.4 from a target at rest and touches
    // it before the target is up to speed, in every episode (fixed starts, seeded noise).
    let mut cfg = Config::default();
    cfg.task.start = Start::Fixed1;
    cfg.task.criterion = Criterion::Touch;
    let ev = evaluate(&cfg, 10, 3, false, |sc, _| Ok(Policy::Greedy.actions(sc))).unwrap();
    assert_eq!(ev.successes, 10);
    assert!(ev.mean_search_time <= 1.0, "{}", ev.mean_search_time);
    assert!(ev.team_catches <= ev.successes);
}
