//! The wasm-bindgen boundary, as JavaScript sees it (runs under `wasm-pack test --node` only).
#![cfg(target_arch = "wasm32")]

use maddpg_e::frame::{header_offset, FRAME_LEN};
use maddpg_e::wasm::{schema, Demo};
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn demo_steps_and_returns_frames_of_the_schema_length() {
    let s: serde_json::Value = serde_json::from_str(&schema()).unwrap();
    assert_eq!(s["frame"]["len"].as_u64().unwrap() as usize, FRAME_LEN);
    let mut demo = Demo::new("{}", 7).unwrap();
    let mut last_step = 0.0;
    for _ in 0..60 {
        let f = demo.step();
        assert_eq!(f.len(), FRAME_LEN);
        last_step = f[header_offset("step").unwrap()];
    }
    assert!(last_step >= 1.0);
}

#[wasm_bindgen_test]
fn bad_config_is_a_js_error_not_a_panic() {
    assert!(Demo::new(r#"{"emotion": {"phi": 1.5}}"#, 1).is_err());
    assert!(Demo::new("not json", 1).is_err());
}
