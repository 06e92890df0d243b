//! docs/DESIGN.md's table of deviations cannot go stale: every value it gives for a preset is
//! that preset's (`Config::preset`), and every field on which `browser` or `touch` differ from
//! `paper` has a row.
#![cfg(not(target_arch = "wasm32"))]

use maddpg_e::config::{Config, PRESETS};
use serde_json::Value;
use std::collections::BTreeMap;

const COLUMNS: [&str; 7] = [
    "field", "SPEC", "paper", "browser", "touch", "why", "evidence",
];

/// The table's rows: field path -> its cells, in `COLUMNS` order.
fn table() -> BTreeMap<String, Vec<String>> {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/DESIGN.md"))
        .expect("docs/DESIGN.md");
    let start = doc
        .find("<!-- deviations")
        .expect("the deviations table's marker");
    let end = doc.find("<!-- /deviations -->").expect("its end marker");
    let mut rows = BTreeMap::new();
    for line in doc[start..end].lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<String> = line
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().trim_matches('`').to_string())
            .collect();
        if cells[0].starts_with("---") {
            continue;
        }
        if cells[0] == "field" {
            assert_eq!(cells, COLUMNS.map(String::from), "the table's header");
            continue;
        }
        assert_eq!(cells.len(), COLUMNS.len(), "row {line}");
        assert!(
            rows.insert(cells[0].clone(), cells).is_none(),
            "a field twice: {line}"
        );
    }
    rows
}

fn at<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(v, |v, k| v.get(k))
}

/// Every leaf path of a JSON object, with its value.
fn leaves(v: &Value, prefix: &str, out: &mut BTreeMap<String, Value>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(x, &p, out);
            }
        }
        _ => {
            out.insert(prefix.to_string(), v.clone());
        }
    }
}

fn same(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

fn preset(name: &str) -> Value {
    serde_json::to_value(Config::preset(name).unwrap()).unwrap()
}

#[test]
fn every_documented_value_is_the_presets() {
    let rows = table();
    assert!(!rows.is_empty());
    for (field, cells) in &rows {
        for (col, name) in [(2, "paper"), (3, "browser"), (4, "touch")] {
            let cfg = preset(name);
            let actual = at(&cfg, field).unwrap_or_else(|| panic!("{field} is no config field"));
            let doc: Value = serde_json::from_str(&cells[col])
                .unwrap_or_else(|e| panic!("{field}, {name}: `{}` is not JSON ({e})", cells[col]));
            assert!(
                same(&doc, actual),
                "docs/DESIGN.md says {field} = {doc} in the {name} preset; it is {actual}"
            );
        }
        // The SPEC column is a value or `-` (SPEC has no such parameter).
        assert!(
            cells[1] == "-" || serde_json::from_str::<Value>(&cells[1]).is_ok(),
            "{field}: SPEC's value `{}`",
            cells[1]
        );
        assert!(!cells[5].is_empty(), "{field} has no reason");
    }
}

/// Every leaf of `of` whose value differs from `base`'s, with both values.
fn changes(of: &Value, base: &Value) -> Vec<(String, Value, Value)> {
    let (mut a, mut b) = (BTreeMap::new(), BTreeMap::new());
    leaves(of, "", &mut a);
    leaves(base, "", &mut b);
    a.into_iter()
        .filter(|(path, v)| !same(v, &b[path]))
        .map(|(path, v)| {
            let was = b[&path].clone();
            (path, v, was)
        })
        .collect()
}

#[test]
fn every_field_a_preset_changes_has_a_row() {
    let rows = table();
    assert_eq!(
        PRESETS,
        ["paper", "browser", "touch"],
        "a new preset needs a column"
    );
    let spec = serde_json::to_value(Config::default()).unwrap();
    // `paper` against SPEC's defaults, and the other presets against `paper`.
    for (name, base, base_name) in [
        ("paper", spec, "SPEC"),
        ("browser", preset("paper"), "paper"),
        ("touch", preset("paper"), "paper"),
    ] {
        for (path, v, was) in changes(&preset(name), &base) {
            let cells = rows.get(&path).unwrap_or_else(|| {
                panic!("{name} sets {path} = {v} ({base_name}: {was}), and docs/DESIGN.md's table has no row for it")
            });
            if base_name == "SPEC" {
                let documented: Value = serde_json::from_str(&cells[1]).unwrap_or(Value::Null);
                assert!(
                    cells[1] == "-" || same(&documented, &was),
                    "docs/DESIGN.md gives SPEC's {path} as {}; Config::default() has {was}",
                    cells[1]
                );
            }
        }
    }
}
