//! The only module that knows about wasm-bindgen: handles for the web worker and the page.
//!
//! State lives in Rust behind one handle; JavaScript gets small results: flat `Float32Array`s
//! whose layouts it reads from [`schema`]. Errors cross as `JsError` carrying the core's message.

use wasm_bindgen::prelude::*;

use crate::config::Config;
use crate::frame::push_frame;
use crate::rng::Rng;
use crate::scenario::Scenario;

/// Every shared array layout, as JSON (see `schema.rs`).
#[wasm_bindgen]
pub fn schema() -> String {
    crate::schema::schema_json()
}

/// The world stepping with the target evading and the chasers driven at random: the whole path
/// from Rust to a canvas, before any learning.
#[wasm_bindgen]
pub struct Demo {
    sc: Scenario,
    rng: Rng,
    episode: usize,
    /// Each chaser's current random action, held for a few steps so that motion is smooth.
    actions: [[f64; 2]; 3],
}

#[wasm_bindgen]
impl Demo {
    /// A demo for a JSON config (`"{}"` for the defaults) and a seed.
    #[wasm_bindgen(constructor)]
    pub fn new(config_json: &str, seed: u32) -> Result<Demo, JsError> {
        let cfg = Config::from_json(config_json).map_err(|e| JsError::new(&e.to_string()))?;
        let mut rng = Rng::new(seed as u64);
        let mut sc = Scenario::new(&cfg);
        sc.reset(&mut rng);
        Ok(Demo {
            sc,
            rng,
            episode: 1,
            actions: [[0.0; 2]; 3],
        })
    }

    /// Advances one step (resetting after an episode ends) and returns the frame to draw.
    pub fn step(&mut self) -> Vec<f32> {
        if self.sc.t % 5 == 0 {
            for a in &mut self.actions {
                *a = [self.rng.uniform(-1.0, 1.0), self.rng.uniform(-0.2, 1.0)];
            }
        }
        let out = self.sc.step(&self.actions, None, &mut self.rng);
        let mut frame = Vec::with_capacity(crate::frame::FRAME_LEN);
        push_frame(&self.sc, self.episode, Some(&out), &mut frame);
        if out.terminated || out.truncated {
            self.sc.reset(&mut self.rng);
            self.episode += 1;
        }
        frame
    }
}
