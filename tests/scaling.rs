//! Worlds of other sizes than the paper's (`world.chasers` 2-8, `world.obstacles` 0-8): the
//! observation and frame layouts by hand for 5 chasers and 1 obstacle, the config's refusals,
//! and, for the smallest, a middling and the largest world, training with every learner kind,
//! exact resume, checkpoints that load only into a world of their size, and the scripted teams.
//! Runs natively and under `wasm-pack test --node`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glam::DVec2;
use maddpg_e::config::{Algorithm, Config, ObsFrame, ObsTarget, Start, TargetBehaviour};
use maddpg_e::evaluate::evaluate;
use maddpg_e::frame::{entity_kinds, entity_offset, frame_len, push_frame};
use maddpg_e::obs::{field, obs_dim, obs_fields, observe};
use maddpg_e::rng::Rng;
use maddpg_e::scenario::{Scenario, StartState};
use maddpg_e::scripted::Policy;
use maddpg_e::trainer::Trainer;
use maddpg_e::world::Team;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

/// The `touch` preset on random starts with `chasers` and `obstacles`, short and small.
fn world(chasers: usize, obstacles: usize, episodes: usize) -> Config {
    let mut cfg = Config::preset("touch").unwrap();
    cfg.task.start = Start::Random;
    cfg.world.chasers = chasers;
    cfg.world.obstacles = obstacles;
    cfg.train.episodes = episodes;
    cfg.train.learning_starts = 60;
    cfg.train.batch_size = 16;
    cfg.validate().unwrap();
    cfg
}

/// Five chasers in a row, one at (0.5, 0.5), the target below them, one obstacle.
fn five_and_one() -> StartState {
    StartState {
        chasers: vec![
            v(0.1, 0.0),
            v(0.2, 0.0),
            v(0.3, 0.0),
            v(0.4, 0.0),
            v(0.5, 0.5),
        ],
        target: v(0.0, -0.5),
        obstacles: vec![v(-0.5, -0.5)],
    }
}

#[test]
fn five_chasers_and_one_obstacle_observe_by_hand() {
    let team = Team {
        chasers: 5,
        obstacles: 1,
        ..Team::default()
    };
    // 5 own + 2 obstacle + 8 other chasers + 5 target values.
    assert_eq!(obs_dim(team), 20);
    let offsets: Vec<(&str, usize, usize)> = obs_fields(team)
        .iter()
        .map(|f| (f.name, f.offset, f.len))
        .collect();
    assert_eq!(
        offsets,
        [
            ("heading", 0, 2),
            ("speed", 2, 1),
            ("pos", 3, 2),
            ("obstacles", 5, 2),
            ("chasers", 7, 8),
            ("target_pos", 15, 2),
            ("target_vel", 17, 2),
            ("target_seen", 19, 1),
            ("catcher", 20, 0),
        ]
    );
    // The paper's layout is unchanged.
    assert_eq!(field("target_seen").unwrap().offset, 17);

    let mut sc = Scenario::new(&world(5, 1, 1));
    let start = five_and_one();
    sc.reset_to(&start, &[0.0; 6]);
    let mut o = vec![0f32; 5 * 20];
    observe(&sc, &mut o);
    let chaser3 = &o[3 * 20..4 * 20];
    let want: [f64; 20] = [
        1.0, 0.0, 0.0, // heading (cos, sin), speed 0
        0.4, 0.0, // own position
        -0.9, -0.5, // the obstacle, relative
        -0.3, 0.0, -0.2, 0.0, -0.1, 0.0, 0.1, 0.5, // chasers 0, 1, 2 and 4, relative
        -0.4, -0.5, // the target, relative (0.64 away, within sense range)
        0.0, 0.0, 1.0, // at rest, seen
    ];
    for (k, (&got, &w)) in chaser3.iter().zip(&want).enumerate() {
        assert!((got as f64 - w).abs() < 1e-6, "offset {k}: {got} != {w}");
    }
}

#[test]
fn the_catcher_flag_marks_the_chaser_nearest_the_target_while_it_is_seen() {
    // Five-and-one: chaser 0 is nearest the target at (0, -0.5) (0.51 away; then 0.54, 0.58,
    // 0.64, 1.12). task.obs_catcher appends one float to every observation, 1 on chaser 0 only,
    // and leaves the first 20 as they were; out of sight (sense range 0.5) it is 0 for all.
    let observe_with = |catcher: bool, range: f64| {
        let mut cfg = world(5, 1, 1);
        cfg.task.obs_catcher = catcher;
        cfg.task.sense_range = range;
        let mut sc = Scenario::new(&cfg);
        sc.reset_to(&five_and_one(), &[0.0; 6]);
        let dim = obs_dim(cfg.team());
        let mut o = vec![0f32; 5 * dim];
        observe(&sc, &mut o);
        (dim, o)
    };
    let (plain_dim, plain) = observe_with(false, 3.0);
    let (dim, flagged) = observe_with(true, 3.0);
    assert_eq!((plain_dim, dim), (20, 21));
    for i in 0..5 {
        let row = &flagged[i * dim..(i + 1) * dim];
        assert_eq!(row[..20], plain[i * 20..(i + 1) * 20], "chaser {i}");
        assert_eq!(row[20], (i == 0) as u8 as f32, "chaser {i}'s flag");
    }
    let (_, unseen) = observe_with(true, 0.5);
    assert!((0..5).all(|i| unseen[i * dim + 20] == 0.0));
}

#[test]
fn a_run_with_the_catcher_flag_trains_resumes_and_keeps_its_checkpoints_apart() {
    let mut cfg = world(3, 2, 4);
    cfg.task.obs_catcher = true;
    cfg.train.learning_starts = 20; // updates from the first episode on
    let mut straight = Trainer::new(cfg.clone()).unwrap();
    let mut first = Trainer::new(cfg).unwrap();
    for _ in 0..3 {
        straight.run_episode().unwrap();
    }
    for _ in 0..2 {
        first.run_episode().unwrap();
    }
    let mut resumed = Trainer::restore(&first.snapshot().unwrap()).unwrap();
    resumed.run_episode().unwrap();
    let last = |t: &mut Trainer| format!("{:?}", t.take_rows().last().unwrap());
    assert_eq!(
        last(&mut straight),
        last(&mut resumed),
        "the resumed run's third episode"
    );
    let bytes = straight.save_checkpoint().unwrap();
    let mut plain = Trainer::new(world(3, 2, 4)).unwrap();
    let err = plain.load_checkpoint(&bytes).unwrap_err().to_string();
    assert!(
        err.contains("the model observes with task.obs_catcher = true, this run with false"),
        "{err}"
    );
}

#[test]
fn the_body_frame_turns_every_relative_vector_by_minus_the_heading() {
    let mut cfg = world(5, 1, 1);
    cfg.task.obs_frame = ObsFrame::Body;
    let mut sc = Scenario::new(&cfg);
    let start = five_and_one();
    // Chaser 3 heads north (pi / 2): ahead is +y, its left is -x.
    sc.reset_to(
        &start,
        &[0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0],
    );
    let mut o = vec![0f32; 5 * 20];
    observe(&sc, &mut o);
    let chaser3 = &o[3 * 20..4 * 20];
    // A world vector (x, y) is (y, -x) in this frame: (ahead, left).
    let want: [f64; 20] = [
        0.0, 1.0, 0.0, // heading (cos, sin) stays in the world's axes, speed 0
        0.4, 0.0, // own position stays in the world's axes
        -0.5, 0.9, // the obstacle at (-0.9, -0.5): behind and to the left
        0.0, 0.3, 0.0, 0.2, 0.0, 0.1, 0.5, -0.1, // chasers 0, 1, 2 and 4
        -0.5, 0.4, // the target at (-0.4, -0.5)
        0.0, 0.0, 1.0, // at rest, seen
    ];
    for (k, (&got, &w)) in chaser3.iter().zip(&want).enumerate() {
        assert!((got as f64 - w).abs() < 1e-6, "offset {k}: {got} != {w}");
    }
}

#[test]
fn the_bearing_gives_the_target_as_a_unit_vector_and_its_distance() {
    // Chaser 3's observation of the five-and-one scene in the body frame, under either mode.
    let chaser3 = |target: ObsTarget| {
        let mut cfg = world(5, 1, 1);
        cfg.task.obs_frame = ObsFrame::Body;
        cfg.task.obs_target = target;
        let mut sc = Scenario::new(&cfg);
        sc.reset_to(
            &five_and_one(),
            &[0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0],
        );
        let mut o = vec![0f32; 5 * 20];
        observe(&sc, &mut o);
        o[3 * 20..4 * 20].to_vec()
    };
    let bearing = chaser3(ObsTarget::Bearing);
    // The target at (-0.4, -0.5) from chaser 3, (-0.5, 0.4) in its frame (as above), is
    // sqrt(0.41) = 0.6403124 away, along (-0.5, 0.4) / 0.6403124 = (-0.7808688, 0.6246950).
    let want = [-0.780_868_8, 0.624_695_0, 0.0, 0.0, 0.640_312_4];
    for (k, (&got, &w)) in bearing[15..].iter().zip(&want).enumerate() {
        assert!(
            (got as f64 - w).abs() < 1e-6,
            "offset {}: {got} != {w}",
            15 + k
        );
    }
    // Everything else is as with the offset.
    assert_eq!(bearing[..15], chaser3(ObsTarget::Offset)[..15]);
}

#[test]
fn frames_follow_the_world() {
    let team = Team {
        chasers: 5,
        obstacles: 1,
        ..Team::default()
    };
    assert_eq!(frame_len(team), 5 + 7 * 5);
    assert_eq!(
        entity_kinds(team),
        ["chaser", "chaser", "chaser", "chaser", "chaser", "target", "obstacle"]
    );
    assert_eq!(entity_offset(team, 6, "radius"), Some(5 + 6 * 5 + 4));
    assert_eq!(entity_offset(team, 7, "x"), None);
    let mut sc = Scenario::new(&world(5, 1, 1));
    sc.reset(&mut Rng::new(2));
    let mut f = Vec::new();
    push_frame(&sc, 1, None, &mut f);
    assert_eq!(f.len(), 40);
    let t = entity_offset(team, 5, "radius").unwrap();
    assert_eq!(f[t], 0.05); // the target's radius, after the five chasers
    let schema: serde_json::Value =
        serde_json::from_str(&maddpg_e::schema::schema_json_for(&sc.cfg)).unwrap();
    assert_eq!(schema["frame"]["len"], 40);
    assert_eq!(schema["obs"]["dim"], 20);
    assert_eq!(schema["world"]["target"], 5);
}

#[test]
fn counts_out_of_range_or_against_table_3_are_refused_in_words() {
    let err = Config::default()
        .set("world.chasers=5")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("task.start = fixed1 places Table 3's 3 chasers and 2 obstacles")
            && err.contains("world.chasers = 5"),
        "{err}"
    );
    let random = Config::default().set("task.start=random").unwrap();
    let err = random.set("world.chasers=9").unwrap_err().to_string();
    assert!(err.contains("world.chasers = 9 is outside [2, 8]"), "{err}");
    let err = random.set("world.obstacles=9").unwrap_err().to_string();
    assert!(
        err.contains("world.obstacles = 9 is outside [0, 8]"),
        "{err}"
    );
    let err = random.set("world.chasers=1").unwrap_err().to_string();
    assert!(err.contains("world.chasers = 1 is outside [2, 8]"), "{err}");
    assert_eq!(random.set("world.chasers=8").unwrap().world.chasers, 8);
}

#[test]
fn small_and_large_worlds_train_resume_and_keep_their_size() {
    for (chasers, obstacles, algo, target) in [
        (2, 0, Algorithm::MaddpgE, TargetBehaviour::Evade),
        (5, 2, Algorithm::MaddpgIcm, TargetBehaviour::Evade),
        (8, 8, Algorithm::Maddpg, TargetBehaviour::Learned),
    ] {
        let mut cfg = world(chasers, obstacles, 4);
        cfg.train.algorithm = algo;
        cfg.task.target = target;
        let what = format!("{chasers} chasers, {obstacles} obstacles, {}", algo.name());
        let mut a = Trainer::new(cfg.clone()).unwrap();
        a.run_episode().unwrap();
        let snap = a.snapshot().unwrap();
        let mut b = Trainer::restore(&snap).unwrap();
        while !a.finished() {
            a.run(64).unwrap();
        }
        while !b.finished() {
            b.run(64).unwrap();
        }
        assert!(a.updates() > 0, "{what}: no update ran");
        let lines = |t: &mut Trainer| {
            t.take_rows()
                .iter()
                .map(|r| r.csv_line())
                .collect::<Vec<_>>()
        };
        assert_eq!(lines(&mut a)[1..], lines(&mut b)[..], "{what}: resume");
        // A checkpoint loads into a run of its own world and gives the same greedy episodes...
        let bytes = a.save_checkpoint().unwrap();
        let mut c = Trainer::new(cfg.clone()).unwrap();
        c.load_checkpoint(&bytes).unwrap();
        let (ea, ec) = (
            a.evaluate(2, 5, true).unwrap(),
            c.evaluate(2, 5, true).unwrap(),
        );
        assert_eq!(ea.frames, ec.frames, "{what}: checkpoint");
        assert_eq!(ea.frames.len() % frame_len(cfg.world.counts()), 0);
        // ...and is refused, in words, by a run of another.
        let mut other = Trainer::new(Config::preset("touch").unwrap()).unwrap();
        let err = other.load_checkpoint(&bytes).unwrap_err().to_string();
        assert!(
            err.contains(&format!(
                "the model is for {chasers} chasers and {obstacles} obstacles, this run has 3 and 2"
            )),
            "{what}: {err}"
        );
    }
}

#[test]
fn scripted_teams_play_every_size() {
    for chasers in 2..=8 {
        let cfg = world(chasers, 2, 1);
        for policy in [Policy::Greedy, Policy::Encircle, Policy::Nearest] {
            let ev = evaluate(&cfg, 3, 1, true, |sc, _| Ok(policy.actions(sc))).unwrap();
            assert_eq!(ev.episodes, 3);
            let len = frame_len(cfg.world.counts());
            assert!(ev.frames.len() >= 2 * len && ev.frames.len() % len == 0);
        }
        // The encircling team takes one station per chaser, each a different one.
        let mut sc = Scenario::new(&cfg);
        sc.reset(&mut Rng::new(chasers as u64));
        let (goals, catcher) = Policy::Encircle.goals(&sc);
        assert_eq!(goals.len(), chasers);
        if catcher.is_none() {
            for i in 0..chasers {
                for j in i + 1..chasers {
                    assert!(
                        goals[i].distance(goals[j]) > 1e-9,
                        "{chasers}: shared station"
                    );
                }
            }
        }
    }
}
