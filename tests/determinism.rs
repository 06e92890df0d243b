//! Same seed and config, the same trajectory bit for bit; random starts never overlap.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::config::{Config, Dynamics, Start, TargetBehaviour};
use maddpg_e::obs::observe;

/// One chaser's observation in the paper's world.
const OBS_DIM: usize = 18;
use maddpg_e::rng::Rng;
use maddpg_e::scenario::Scenario;

/// Positions, observations and rewards of `episodes` episodes with random chaser actions.
fn trajectory(cfg: &Config, seed: u64, episodes: usize) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    let mut sc = Scenario::new(cfg);
    let mut obs = vec![0.0f32; 3 * OBS_DIM];
    let mut trace = Vec::new();
    for _ in 0..episodes {
        sc.reset(&mut rng);
        loop {
            let a: [[f64; 2]; 3] =
                std::array::from_fn(|_| [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)]);
            let out = sc.step(&a, None, &mut rng);
            observe(&sc, &mut obs);
            trace.extend(sc.world.movers.iter().flat_map(|m| [m.pos.x, m.pos.y]));
            trace.extend(obs.iter().map(|&x| x as f64));
            trace.extend(out.rewards.iter().map(|r| r.extrinsic()));
            if out.terminated || out.truncated {
                break;
            }
        }
    }
    trace
}

fn configs() -> Vec<Config> {
    let mut out = Vec::new();
    for dynamics in [Dynamics::Paper, Dynamics::Mpe] {
        for target in [TargetBehaviour::Evade, TargetBehaviour::Random] {
            let mut c = Config::default();
            c.world.dynamics = dynamics;
            c.task.target = target;
            c.task.start = Start::Random;
            out.push(c);
        }
    }
    out
}

#[test]
fn same_seed_same_trajectory() {
    for cfg in configs() {
        let a = trajectory(&cfg, 42, 4);
        let b = trajectory(&cfg, 42, 4);
        assert!(a.len() > 100);
        // Bit for bit, not approximately.
        assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
        let c = trajectory(&cfg, 43, 4);
        assert_ne!(a, c, "another seed gives another run");
    }
}

#[test]
fn random_starts_do_not_overlap_and_stay_in_their_boxes() {
    let mut cfg = Config::default();
    cfg.task.start = Start::Random;
    let mut sc = Scenario::new(&cfg);
    let mut rng = Rng::new(5);
    for _ in 0..200 {
        sc.reset(&mut rng);
        let w = &sc.world;
        for a in 0..6 {
            let p = w.position(a);
            let b = if a < 4 { 0.9 } else { 0.7 };
            assert!(p.x.abs() <= b && p.y.abs() <= b, "entity {a} at {p}");
            for b in a + 1..6 {
                let gap = p.distance(w.position(b)) - w.radius(a) - w.radius(b);
                assert!(gap >= 0.0, "entities {a} and {b} overlap by {}", -gap);
            }
        }
    }
}

#[test]
fn fixed_starts_are_table3() {
    let mut cfg = Config::default();
    let mut rng = Rng::new(0);
    cfg.task.start = Start::Fixed2;
    let mut sc = Scenario::new(&cfg);
    sc.reset(&mut rng);
    assert_eq!(sc.world.movers[0].pos, glam::DVec2::new(0.45, -0.15));
    assert_eq!(sc.world.movers[3].pos, glam::DVec2::new(0.65, 0.0));
    assert_eq!(sc.world.obstacles[1], glam::DVec2::new(0.40, -0.55));
}

#[test]
fn evading_target_flees_and_outruns_a_lone_chaser() {
    // One chaser drives straight at the target for a whole episode; the other two sit in the
    // far corners. The faster target keeps away from it, walls and obstacles included.
    let mut cfg = Config::default();
    cfg.task.criterion = maddpg_e::config::Criterion::Touch;
    let v = glam::DVec2::new;
    let start = maddpg_e::scenario::StartState {
        chasers: vec![v(-0.5, 0.0), v(-0.9, 0.9), v(-0.9, -0.9)],
        target: v(0.0, 0.0),
        obstacles: vec![v(0.5, 0.5), v(0.4, -0.5)],
    };
    for seed in 0..5 {
        let mut rng = Rng::new(seed);
        let mut sc = Scenario::new(&cfg);
        sc.reset_to(&start, &[0.0; 4]);
        let mut min_d = f64::INFINITY;
        for _ in 0..50 {
            let me = sc.world.movers[0];
            let to = sc.world.movers[3].pos - me.pos;
            let turn = maddpg_e::world::wrap_angle(to.y.atan2(to.x) - me.heading) / 0.5;
            let a = [[turn.clamp(-1.0, 1.0), 1.0], [0.0, 0.0], [0.0, 0.0]];
            let out = sc.step(&a, None, &mut rng);
            min_d = min_d.min(sc.world.movers[0].pos.distance(sc.world.movers[3].pos));
            assert!(
                !out.terminated,
                "seed {seed}: a lone chaser touched the evading target"
            );
        }
        assert!(min_d > 0.125, "seed {seed}: min distance {min_d}");
    }
}

#[test]
fn evading_target_stands_only_when_hemmed_in() {
    // SPEC 1.3 as calibrated (README, "A task that needs the team"): a heading is a way out when
    // its 0.5 look-ahead clears walls and obstacles and passes no chaser closer than 0.4. A ring
    // of three chasers at 0.3 passes every heading within 0.3 sin 60 = 0.26 of a chaser: the
    // target brakes (eq. 4, a1 = -1). One chaser at 0.3 leaves it the way straight away: it runs
    // at full throttle. Obstacles far in the corners; no noise, so that the answer is exact.
    let v = glam::DVec2::new;
    let mut cfg = Config::default();
    cfg.task.evade.noise = 0.0;
    let ring = |deg: f64| glam::DVec2::from_angle(deg.to_radians()) * 0.3;
    let obstacles = [v(-0.75, -0.75), v(0.75, 0.75)];
    let step_target = |chasers: [glam::DVec2; 3]| {
        let mut sc = maddpg_e::scenario::Scenario::new(&cfg);
        let start = maddpg_e::scenario::StartState {
            chasers: chasers.to_vec(),
            target: v(0.0, 0.0),
            obstacles: obstacles.to_vec(),
        };
        sc.reset_to(&start, &[0.0; 4]);
        sc.world.movers[3].speed = 1.0;
        sc.step(&[[0.0, 0.0]; 3], None, &mut Rng::new(1));
        sc.world.movers[3].speed
    };
    // Hemmed in: from 1.0 down by a1 * accel * dt = 4 * 0.1.
    let hemmed = step_target([ring(90.0), ring(210.0), ring(330.0)]);
    assert!((hemmed - 0.6).abs() < 1e-12, "{hemmed}");
    // One chaser near, the others far in the corners: up to top speed 1.3 (1.0 + 0.4, capped).
    let lone = step_target([ring(180.0), v(-0.9, 0.9), v(0.9, -0.9)]);
    assert!((lone - 1.3).abs() < 1e-12, "{lone}");
}
