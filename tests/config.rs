//! Config from JSON: defaults, partial overrides, and refusals that name the field.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::config::{Config, Dynamics, Start};

fn err(json: &str) -> String {
    Config::from_json(json).unwrap_err().to_string()
}

#[test]
fn defaults_are_the_spec() {
    let c = Config::from_json("{}").unwrap();
    assert_eq!(c, Config::default());
    assert_eq!(c.world.dynamics, Dynamics::Paper);
    assert_eq!((c.world.dt, c.task.episode_len), (0.1, 50));
    assert_eq!(
        (c.world.chaser.radius, c.world.target.max_speed),
        (0.075, 1.3)
    );
    assert_eq!(
        (c.emotion.phi, c.emotion.delta, c.emotion.omega, c.emotion.k),
        (1.0, 0.5, 0.5, 0.5)
    );
    assert_eq!((c.emotion.rho_min, c.emotion.rho_max), (-1.0, 2.0));
    assert_eq!(c.reward.lambda, 0.1);
}

#[test]
fn partial_json_overrides_only_what_it_names() {
    let c = Config::from_json(r#"{"world": {"dynamics": "mpe"}, "task": {"start": "random"}}"#)
        .unwrap();
    assert_eq!(c.world.dynamics, Dynamics::Mpe);
    assert_eq!(c.task.start, Start::Random);
    assert_eq!(c.world.dt, 0.1);
}

#[test]
fn out_of_range_names_field_and_range() {
    assert!(err(r#"{"emotion": {"phi": 1.5}}"#).contains("emotion.phi = 1.5 is outside [0, 1]"));
    assert!(err(r#"{"emotion": {"k": -0.1}}"#).contains("emotion.k = -0.1 is outside [0, 1]"));
    assert!(err(r#"{"task": {"episode_len": 0}}"#)
        .contains("task.episode_len = 0 is outside [1, 10000]"));
    assert!(err(r#"{"world": {"dt": 0}}"#).contains("world.dt = 0 is outside (0, 1]"));
    assert!(err(r#"{"train": {"demo_policy": "greedy"}}"#).contains("demo_policy"));
    let both = err(r#"{"emotion": {"rho_min": 3, "rho_max": 2}}"#);
    assert!(
        both.contains("emotion.rho_min = 3 must be below emotion.rho_max = 2"),
        "{both}"
    );
    // Every bad field is listed, not just the first.
    let many = err(r#"{"emotion": {"phi": 2, "omega": 2}}"#);
    assert!(
        many.contains("emotion.phi") && many.contains("emotion.omega"),
        "{many}"
    );
}

#[test]
fn wrong_type_unknown_field_and_bad_variant_name_the_path() {
    let e = err(r#"{"emotion": {"phi": "high"}}"#);
    assert!(
        e.contains("emotion.phi") && e.contains("invalid type"),
        "{e}"
    );
    let e = err(r#"{"emotion": {"ph": 1}}"#);
    assert!(
        e.contains("emotion") && e.contains("unknown field `ph`"),
        "{e}"
    );
    let e = err(r#"{"world": {"dynamics": "newton"}}"#);
    assert!(
        e.contains("world.dynamics") && e.contains("unknown variant `newton`"),
        "{e}"
    );
    let e = err(r#"{"emotion": "#);
    assert!(e.starts_with("invalid config"), "{e}");
}

#[test]
fn the_speed_action_is_refused_without_eq4_speed() {
    let mut cfg = Config::default();
    cfg.world.dynamics = Dynamics::Mpe;
    cfg.task.chaser_action = maddpg_e::config::ChaserAction::Speed;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(err.contains("task.chaser_action = speed"), "{err}");
    assert!(err.contains("world.dynamics = paper"), "{err}");
}

#[test]
fn retired_probe_options_read_at_their_neutral_value_only() {
    // An earlier config.json (every field written out) still reads: the removed options hold
    // the value under which they changed nothing.
    let old = r#"{"train": {"n_step": 1, "twin_critics": false, "target_noise": 0.0,
        "target_noise_clip": 0.5, "policy_delay": 1, "demo_noise": 1.0, "penalty_ramp": 0,
        "success_ramp": 0, "approach_shaping": 0.0}, "reward": {"distance_floor": 0.0}}"#;
    assert_eq!(Config::from_json(old).unwrap(), Config::default());
    let e = err(r#"{"train": {"success_ramp": 2500}}"#);
    assert!(
        e.contains("train.success_ramp = 2500 is no longer an option")
            && e.contains("only its neutral value 0 is accepted"),
        "{e}"
    );
    let e = Config::default()
        .set("train.twin_critics=true")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("train.twin_critics = true is no longer an option"),
        "{e}"
    );
    // A field that never existed is still an unknown field.
    assert!(err(r#"{"train": {"n_stepz": 1}}"#).contains("train.n_stepz: unknown field"));
}

#[test]
fn no_preset_has_a_teacher_and_the_teacher_is_one_opt_in() {
    use maddpg_e::config::{DemoPolicy, PRESETS};
    for p in PRESETS {
        let c = Config::preset(p).unwrap();
        assert!(
            !c.has_teacher(),
            "preset {p} trains with a scripted teacher"
        );
        assert_eq!(
            (c.train.demo_episodes, c.train.demo_bc, c.train.dagger),
            (0, 0.0, 0.0)
        );
        // The opt-in sets the teacher's fields and nothing else.
        let t = c.with_teacher().unwrap();
        assert!(t.has_teacher());
        assert_eq!((t.train.demo_episodes, t.train.demo_batch), (500, 128));
        assert_eq!((t.train.demo_bc, t.train.dagger), (10.0, 100.0));
        assert_eq!(
            (t.train.demo_policy, t.train.demo_q_filter),
            (DemoPolicy::Wait, false)
        );
        let mut back = t.clone();
        back.train.demo_episodes = c.train.demo_episodes;
        back.train.demo_bc = c.train.demo_bc;
        back.train.demo_batch = c.train.demo_batch;
        back.train.demo_policy = c.train.demo_policy;
        back.train.demo_q_filter = c.train.demo_q_filter;
        back.train.dagger = c.train.dagger;
        assert_eq!(back, c, "{p}: the teacher changed another field");
    }
}
