//! The only module that knows about wasm-bindgen: handles for the web worker and the page.
//!
//! State lives in Rust behind one handle; JavaScript gets small results: flat `Float32Array`s
//! whose layouts it reads from [`schema`] (frames, metric rows, the emotion preview). Errors
//! cross as `JsError` carrying the core's message, so the page can show it as it is.

use glam::DVec2;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::config::{Config, TargetBehaviour};
use crate::env::emotion::Emotion;
use crate::env::frame::push_frame;
use crate::env::obs::{obs_dim, observe};
use crate::env::scenario::Scenario;
use crate::learn::metrics::METRIC_COLUMNS;
use crate::learn::trainer::Trainer;
use crate::rng::Rng;

fn js(e: crate::Error) -> JsError {
    JsError::new(&e.to_string())
}

/// Every shared array layout and both presets, as JSON (see `schema.rs`).
#[wasm_bindgen]
pub fn schema() -> String {
    crate::web::schema::schema_json()
}

/// The full config of a preset with `overrides_json` (any subset of fields) merged over it.
#[wasm_bindgen]
pub fn resolve_config(preset: &str, overrides_json: &str) -> Result<String, JsError> {
    let cfg = Config::preset(preset)
        .map_err(js)?
        .merge_json(overrides_json)
        .map_err(js)?;
    Ok(cfg.to_json())
}

/// The training benchmark of `experiments/bench.rs` in this build, as JSON (keys in
/// `bench::KEYS`, plus `"target": "wasm"`); `scale` multiplies every workload.
#[wasm_bindgen]
pub fn bench_json(scale: f64) -> Result<String, JsError> {
    // `performance.now()` where there is one (pages, workers, Node): `Date.now()` counts whole
    // milliseconds, and a small-scale run's 400 actions (about 1 ms) then measured 0.
    let perf = js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("performance"))
        .ok()
        .filter(|p| p.is_object());
    let now = perf.as_ref().and_then(|p| {
        js_sys::Reflect::get(p, &JsValue::from_str("now"))
            .ok()
            .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
    });
    let clock = move || match (&perf, &now) {
        (Some(p), Some(f)) => f.call0(p).ok().and_then(|v| v.as_f64()).unwrap_or(0.0) / 1000.0,
        _ => js_sys::Date::now() / 1000.0,
    };
    let mut v = crate::experiments::bench::run(&clock, scale).map_err(js)?;
    v["target"] = serde_json::json!("wasm");
    Ok(v.to_string())
}

/// The emotion sandbox: eqs. 10-14 over a hand-made sequence of episodes (see
/// [`crate::env::emotion::sequence`]), with the emotion weights and rewards of `config_json` (a
/// full or partial config). Inputs and outputs follow `schema.sandbox`.
#[wasm_bindgen]
pub fn emotion_sequence(config_json: &str, inputs: Vec<f64>) -> Result<Vec<f64>, JsError> {
    let cfg = Config::from_json(config_json).map_err(js)?;
    crate::env::emotion::sequence(
        cfg.emotion,
        cfg.reward.search_bonus,
        cfg.reward.obstacle_penalty,
        cfg.world.chasers,
        &inputs,
    )
    .map_err(js)
}

/// You steer the target against the current chasers (greedy), with the emotion panel live.
struct Play {
    sc: Scenario,
    rng: Rng,
    episode: usize,
    emotion: Emotion,
}

/// A training run, driven in chunks by the web worker.
#[wasm_bindgen]
pub struct Playground {
    tr: Trainer,
    play: Option<Play>,
}

#[wasm_bindgen]
impl Playground {
    /// A run of preset `preset` with `overrides_json` merged over it (seed in `train.seed`).
    #[wasm_bindgen(constructor)]
    pub fn new(preset: &str, overrides_json: &str) -> Result<Playground, JsError> {
        let cfg = Config::preset(preset)
            .map_err(js)?
            .merge_json(overrides_json)
            .map_err(js)?;
        Ok(Playground {
            tr: Trainer::new(cfg).map_err(js)?,
            play: None,
        })
    }

    /// Takes up to `steps` environment steps; returns how many were taken.
    pub fn run(&mut self, steps: u32) -> Result<u32, JsError> {
        Ok(self.tr.run(steps as usize).map_err(js)? as u32)
    }

    /// Rows finished since the last call, `METRIC_COLUMNS.len()` floats each.
    pub fn take_rows(&mut self) -> Vec<f32> {
        let rows = self.tr.take_rows();
        let mut out = Vec::with_capacity(rows.len() * METRIC_COLUMNS.len());
        for r in rows {
            out.extend(r.numeric().iter().map(|&x| x as f32));
        }
        out
    }

    pub fn episodes_done(&self) -> u32 {
        self.tr.episodes_done() as u32
    }

    pub fn total_steps(&self) -> f64 {
        self.tr.total_steps() as f64
    }

    pub fn updates(&self) -> f64 {
        self.tr.updates() as f64
    }

    pub fn finished(&self) -> bool {
        self.tr.finished()
    }

    /// The training episode's current state, one frame.
    pub fn frame(&self) -> Vec<f32> {
        self.tr.frame()
    }

    /// The frames of one greedy episode from a start drawn with `seed` (training is untouched).
    pub fn greedy_episode(&self, seed: u32) -> Result<Vec<f32>, JsError> {
        Ok(self.tr.evaluate(1, seed as u64, true).map_err(js)?.frames)
    }

    /// One episode of a scripted team (`greedy` or `encircle`, see `scripted.rs`) on this run's
    /// task, as flat frames (start included), seeded by `seed`: what a team without learning
    /// does.
    pub fn scripted_episode(&self, policy: &str, seed: u32) -> Result<Vec<f32>, JsError> {
        let policy = crate::env::scripted::Policy::parse(policy).map_err(js)?;
        let ev = crate::env::evaluate::evaluate(&self.tr.cfg, 1, seed as u64, true, |sc, _| {
            Ok(policy.actions(sc))
        })
        .map_err(js)?;
        Ok(ev.frames)
    }

    /// Merges `overrides_json` over the current config; it applies from the next episode to
    /// start, whose number is returned (the page marks it on the charts).
    pub fn apply(&mut self, overrides_json: &str) -> Result<u32, JsError> {
        let cfg = self.tr.cfg.merge_json(overrides_json).map_err(js)?;
        self.tr.update_config(cfg).map_err(js)?;
        let running = if self.tr.between_episodes() { 0 } else { 1 };
        Ok((self.tr.episodes_done() + 1 + running) as u32)
    }

    /// The full current config as JSON.
    pub fn config_json(&self) -> String {
        self.tr.cfg.to_json()
    }

    /// The layouts of this run's world (its frames hold `world.chasers` chasers and
    /// `world.obstacles` obstacles), as [`schema`] gives them for the paper's world.
    pub fn schema_json(&self) -> String {
        crate::web::schema::schema_json_for(&self.tr.cfg)
    }

    /// The model as safetensors bytes (weights and config).
    pub fn save_model(&self) -> Result<Vec<u8>, JsError> {
        self.tr.save_checkpoint().map_err(js)
    }

    /// Loads a model saved by `save_model` or the CLI; a bad file changes nothing.
    pub fn load_model(&mut self, bytes: &[u8]) -> Result<(), JsError> {
        self.tr.load_checkpoint(bytes).map_err(js)
    }

    /// Starts a play episode: you steer the target, the chasers act greedily.
    pub fn play_start(&mut self, seed: u32) {
        let mut cfg = self.tr.cfg.clone();
        cfg.task.target = TargetBehaviour::External;
        let mut rng = Rng::new(seed as u64);
        let mut sc = Scenario::new(&cfg);
        sc.reset(&mut rng);
        let episode = self.play.as_ref().map_or(1, |p| p.episode + 1);
        self.play = Some(Play {
            sc,
            rng,
            episode,
            emotion: self.tr.emotion.clone(),
        });
    }

    /// One play step with the target heading along (dx, dy) (both 0: slow down); returns the
    /// frame. Starts a new play episode when the last one ended.
    pub fn play_step(&mut self, dx: f64, dy: f64) -> Result<Vec<f32>, JsError> {
        if self.play.is_none() {
            self.play_start(1);
        }
        let play = self.play.as_mut().expect("play started");
        let team = play.sc.cfg.team();
        let mut obs = vec![0f32; team.chasers * obs_dim(team)];
        observe(&play.sc, &mut obs);
        let act = self.tr.agents.act(&obs).map_err(js)?;
        let chasers = crate::learn::maddpg::action_pairs(&act);
        let dir = DVec2::new(dx, dy);
        let target = play
            .sc
            .steer(dir, if dir == DVec2::ZERO { 0.0 } else { 1.0 });
        let out = play.sc.step(&chasers, Some(target), &mut play.rng);
        let mut frame = Vec::with_capacity(crate::env::frame::frame_len(team));
        push_frame(&play.sc, play.episode, Some(&out), &mut frame);
        if out.terminated || out.truncated {
            let counts = play.sc.tally.counts();
            play.emotion.finish_episode(&counts);
            play.episode += 1;
            play.sc.reset(&mut play.rng);
        }
        Ok(frame)
    }

    /// The running play episode's emotion arithmetic so far, as if it ended now
    /// (`schema.emotion_terms` order).
    pub fn play_emotion(&self) -> Vec<f64> {
        let Some(play) = &self.play else {
            return Vec::new();
        };
        let counts = play.sc.tally.counts();
        let s = play.emotion.clone().finish_episode(&counts);
        vec![
            counts.k_joy as f64,
            counts.k_sad as f64,
            counts.k_fear as f64,
            counts.r_sad,
            s.h_change,
            s.h_prev,
            s.h,
            s.e as f64,
            s.c,
        ]
    }
}
