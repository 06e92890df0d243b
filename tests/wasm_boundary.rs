//! The wasm-bindgen boundary, as JavaScript sees it (runs under `wasm-pack test --node` only).
#![cfg(target_arch = "wasm32")]

use maddpg_e::wasm::schema;
use wasm_bindgen_test::wasm_bindgen_test;

/// Floats per frame in the paper's world: 5 header fields, then 6 entities of 5 fields.
const FRAME_LEN: usize = 5 + 6 * 5;

#[wasm_bindgen_test]
fn playground_trains_in_chunks_and_exports_rows_of_the_schema_width() {
    use maddpg_e::metrics::{column, METRIC_COLUMNS};
    use maddpg_e::wasm::Playground;
    // The browser preset, shrunk: two demonstration episodes of the nearest script, then the
    // actors with DAgger's labels (its cloning and label terms run in wasm too).
    let overrides = r#"{"train": {"episodes": 3, "batch_size": 32, "learning_starts": 32,
        "update_every": 10, "demo_episodes": 2, "demo_batch": 16}}"#;
    let s: serde_json::Value = serde_json::from_str(&schema()).unwrap();
    assert_eq!(s["frame"]["len"].as_u64().unwrap() as usize, FRAME_LEN);
    assert_eq!(
        s["metrics"]["columns"].as_array().unwrap().len(),
        METRIC_COLUMNS.len()
    );
    let mut pg = Playground::new("browser", overrides).unwrap();
    let mut rows = Vec::new();
    while !pg.finished() {
        assert!(pg.run(40).unwrap() <= 40);
        rows.extend(pg.take_rows());
        assert_eq!(pg.frame().len(), FRAME_LEN);
    }
    assert_eq!(rows.len(), 3 * METRIC_COLUMNS.len());
    assert_eq!(rows[column("episode").unwrap()], 1.0);
    assert!(pg.updates() > 0.0);
    let frames = pg.greedy_episode(3).unwrap();
    assert_eq!(frames.len() % FRAME_LEN, 0);
    // A checkpoint survives the trip through bytes; junk is refused and training goes on.
    let bytes = pg.save_model().unwrap();
    pg.load_model(&bytes).unwrap();
    assert!(pg.load_model(b"junk").is_err());
    assert!(pg.apply(r#"{"emotion": {"phi": 2}}"#).is_err());
    // Training has ended between episodes: the change applies from the next one to start.
    assert_eq!(pg.apply(r#"{"emotion": {"phi": 0.5}}"#).unwrap(), 4);
    // A scripted team's episode: whole frames, and a name it does not know is an error.
    let frames = pg.scripted_episode("greedy", 3).unwrap();
    assert!(frames.len() >= 2 * FRAME_LEN && frames.len().is_multiple_of(FRAME_LEN));
    assert!(pg.scripted_episode("rush", 3).is_err());
    // Play mode.
    pg.play_start(1);
    for _ in 0..5 {
        assert_eq!(pg.play_step(1.0, 0.0).unwrap().len(), FRAME_LEN);
    }
    assert_eq!(pg.play_emotion().len(), 9);
}

#[wasm_bindgen_test]
fn bad_presets_and_overrides_are_errors() {
    use maddpg_e::wasm::{resolve_config, Playground};
    assert!(Playground::new("huge", "{}").is_err());
    assert!(Playground::new("browser", r#"{"train": {"batch_size": 0}}"#).is_err());
    assert!(resolve_config("paper", r#"{"emotion": {"k": 3}}"#).is_err());
    let cfg: serde_json::Value =
        serde_json::from_str(&resolve_config("browser", "{}").unwrap()).unwrap();
    let browser = maddpg_e::Config::preset("browser").unwrap();
    assert_eq!(cfg["train"]["episodes"], browser.train.episodes);
    assert_eq!(
        cfg["world"]["chaser"]["radius"],
        browser.world.chaser.radius
    );
}

#[wasm_bindgen_test]
fn the_sandbox_runs_eqs_10_to_14_and_refuses_bad_counts() {
    use maddpg_e::wasm::emotion_sequence;
    let s: serde_json::Value = serde_json::from_str(&schema()).unwrap();
    let width = s["sandbox"]["outputs"].as_array().unwrap().len();
    // success, failure: H_1 = 1 * 1 * 10 + 0.5 * 2 * (-0.05) = 9.95; H_2 = 9.95 - 0.075.
    let out = emotion_sequence("{}", vec![1.0, 0.0, -0.05, 0.0, 0.0, -0.05]).unwrap();
    assert_eq!(out.len(), 2 * width);
    assert!((out[3] - 9.95).abs() < 1e-12 && (out[width + 3] - 9.875).abs() < 1e-12);
    assert!(emotion_sequence("{}", vec![4.0, 0.0, 0.0]).is_err());
    assert!(emotion_sequence("{}", vec![1.0, 0.0]).is_err());
    assert!(emotion_sequence(r#"{"emotion": {"k": 9}}"#, vec![1.0, 0.0, 0.0]).is_err());
}

#[wasm_bindgen_test]
fn the_benchmark_runs_in_wasm_with_every_key() {
    let v: serde_json::Value =
        serde_json::from_str(&maddpg_e::wasm::bench_json(0.002).unwrap()).unwrap();
    assert_eq!(v["target"], "wasm");
    for k in maddpg_e::experiments::bench::KEYS {
        assert!(v.get(k).is_some(), "{k} missing");
    }
    assert!(v["update_rounds_per_s"]["256"].as_f64().unwrap() > 0.0);
    assert_eq!(v["roofline"]["peak_kernel"], "simd128");
}

#[wasm_bindgen_test]
fn the_peaks_flops_do_not_wrap_in_32_bits() {
    use maddpg_e::experiments::roofline::peak_flops;
    // 2^27 steps of the SIMD128 block (8 accumulators of 4 lanes, a multiply and an add: 64
    // FLOPs a step; 0.17 s at 50 GFLOP/s) are 2^33 FLOPs, above 2^32, which a count in wasm's
    // 32-bit usize wrapped (to 0 here; the bench's peak then read low).
    let steps = 1usize << 27;
    assert_eq!(peak_flops("simd128", steps), (steps as f64) * 64.0);
    assert!(peak_flops("simd128", steps) > u32::MAX as f64);
}

#[wasm_bindgen_test]
fn a_playground_of_five_chasers_exports_its_own_layout() {
    use maddpg_e::wasm::Playground;
    let five = r#"{"world": {"chasers": 5}, "task": {"start": "random"},
        "train": {"episodes": 2, "batch_size": 16, "learning_starts": 40}}"#;
    let mut pg = Playground::new("touch", five).unwrap();
    let s: serde_json::Value = serde_json::from_str(&pg.schema_json()).unwrap();
    let len = 5 + 8 * 5; // 5 chasers, the target, 2 obstacles
    assert_eq!(s["frame"]["len"].as_u64().unwrap() as usize, len);
    assert_eq!(s["world"]["target"], 5);
    assert_eq!(s["obs"]["dim"], 22);
    while !pg.finished() {
        pg.run(50).unwrap();
    }
    assert_eq!(pg.frame().len(), len);
    assert_eq!(pg.greedy_episode(1).unwrap().len() % len, 0);
    pg.play_start(1);
    assert_eq!(pg.play_step(0.0, 1.0).unwrap().len(), len);
    // A model of this world does not load into the paper's, and says why.
    let bytes = pg.save_model().unwrap();
    let mut paper = Playground::new("touch", "{}").unwrap();
    assert!(paper.load_model(&bytes).is_err());
    // Table 3's fixed starts place 3 chasers.
    assert!(Playground::new("touch", r#"{"world": {"chasers": 5}}"#).is_err());
}
