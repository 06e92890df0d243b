//! `maddpg-e rollout`: the JSON contract, and one-line errors with a non-zero exit.
#![cfg(not(target_arch = "wasm32"))]

use std::io::Write;
use std::process::{Command, Stdio};

fn rollout(input: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_maddpg-e"))
        .args(["rollout", "--input", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

const GOOD: &str = r#"{"dynamics": "paper", "chasers": [[-0.6, 0.3], [0, 0.5], [0.5, -0.2]],
  "target": [0, 0.1], "obstacles": [[-0.1, -0.15], [0.55, 0.55]],
  "actions": [[[0, 1], [0, 1], [0, 1], [0, 0]], [[0, 1], [0, 1], [0, 1], [0, 0]]]}"#;

#[test]
fn prints_one_step_per_action() {
    let (code, out, err) = rollout(GOOD);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let steps = v["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 2);
    for key in [
        "chasers",
        "chaser_velocities",
        "target",
        "target_velocity",
        "rewards",
        "searched",
        "terminated",
    ] {
        assert!(steps[0].get(key).is_some(), "missing {key}");
    }
    // Paper mode: speed 0.3 along heading 0 after one full-throttle step.
    assert!((steps[0]["chaser_velocities"][0][0].as_f64().unwrap() - 0.3).abs() < 1e-12);
}

#[test]
fn keeps_stepping_after_success() {
    // Chaser 0 starts on the target (contained): every step is a success, none is dropped.
    let input = r#"{"dynamics": "paper", "chasers": [[0.5, 0.0], [-0.5, 0.5], [-0.5, -0.5]],
      "target": [0.5, 0.0], "obstacles": [[-0.1, 0.0], [0.0, 0.8]],
      "actions": [[[0, 0], [0, 0], [0, 0], [0, 0]], [[0, 0], [0, 0], [0, 0], [0, 0]], [[0, 0], [0, 0], [0, 0], [0, 0]]]}"#;
    let (code, out, err) = rollout(input);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let steps = v["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 3);
    assert!(steps
        .iter()
        .all(|s| s["terminated"] == true && s["searched"][0] == true));
}

#[test]
fn bad_input_is_one_line_and_non_zero() {
    let cases = [
        ("{not json", "invalid input"),
        (
            &GOOD.replace(
                "[[-0.6, 0.3], [0, 0.5], [0.5, -0.2]]",
                "[[-0.6, 0.3], [0, 0.5]]",
            ),
            "chasers",
        ),
        (
            &GOOD.replace(
                "[[0, 1], [0, 1], [0, 1], [0, 0]], [[0, 1]",
                "[[0, 1.5], [0, 1], [0, 1], [0, 0]], [[0, 1]",
            ),
            "actions[0][0][1] = 1.5 is outside [-1, 1]",
        ),
        (&GOOD.replace("\"paper\"", "\"newton\""), "dynamics"),
        (&GOOD.replace("[0, 0.1]", "[0, 1e999]"), "target"),
        (
            &GOOD.replace("\"dynamics\"", "\"dynamix\""),
            "unknown field",
        ),
    ];
    for (input, needle) in cases {
        let (code, out, err) = rollout(input);
        assert_ne!(code, 0, "accepted: {input}");
        assert!(out.is_empty());
        assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
        assert!(err.contains(needle), "{err:?} lacks {needle:?}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn bad_flags_and_missing_file_are_one_line() {
    let out = Command::new(env!("CARGO_BIN_EXE_maddpg-e"))
        .args(["rollout", "--bogus"])
        .output()
        .unwrap();
    assert_ne!(out.status.code(), Some(0));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr)
            .trim_end()
            .lines()
            .count(),
        1
    );
    let out = Command::new(env!("CARGO_BIN_EXE_maddpg-e"))
        .args(["rollout", "--input", "/nonexistent/x.json"])
        .output()
        .unwrap();
    assert_ne!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot read --input /nonexistent/x.json"),
        "{err}"
    );
}
