//! Checkpoints: weights and the config that made them, as safetensors bytes, so that the same
//! code serves files natively and uploads in the browser.
//!
//! Loading checks the format tag, the observation and action sizes, and every tensor's name,
//! shape and dtype against the model before it changes anything: a corrupt or mismatched file
//! is refused with a clear error and the current model is left untouched.

use std::collections::HashMap;

use candle_core::{Device, Tensor, Var};
use safetensors::SafeTensors;

use crate::config::Config;
use crate::env::obs::obs_dim;
use crate::error::{Error, Result};
use crate::learn::replay::ACT_DIM;

/// The metadata's format tag.
pub const FORMAT: &str = "maddpg-e-checkpoint/1";

fn meta(cfg: &Config) -> HashMap<String, String> {
    HashMap::from([
        ("format".into(), FORMAT.into()),
        (
            "config".into(),
            serde_json::to_string(cfg).expect("a config serialises"),
        ),
        ("obs_dim".into(), obs_dim(cfg.team()).to_string()),
        ("act_dim".into(), ACT_DIM.to_string()),
        ("chasers".into(), cfg.world.chasers.to_string()),
    ])
}

/// Serialises `vars` (name, variable) with `cfg` in the metadata.
pub fn save(cfg: &Config, vars: &[(String, Var)]) -> Result<Vec<u8>> {
    let tensors: Vec<(&str, &candle_core::Tensor)> = vars
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_tensor()))
        .collect();
    safetensors::serialize(tensors, Some(meta(cfg)))
        .map_err(|e| Error::Checkpoint(format!("cannot serialise: {e}")))
}

/// The metadata of a safetensors file whose `format` tag is `format`; `what` names the kind
/// of file in the error (`checkpoint`, `snapshot`).
pub(crate) fn read_metadata(
    bytes: &[u8],
    format: &str,
    what: &str,
) -> Result<HashMap<String, String>> {
    let (_, header) = SafeTensors::read_metadata(bytes)
        .map_err(|e| Error::Checkpoint(format!("not a safetensors file ({e})")))?;
    let m = header
        .metadata()
        .clone()
        .ok_or_else(|| Error::Checkpoint(format!("no metadata: not a maddpg-e {what}")))?;
    let tag = m.get("format").ok_or_else(|| {
        Error::Checkpoint(format!("metadata lacks `format`: not a maddpg-e {what}"))
    })?;
    if tag != format {
        return Err(Error::Checkpoint(format!(
            "format is {tag}, expected {format}"
        )));
    }
    Ok(m)
}

/// The config stored in a checkpoint, after checking the format and the sizes.
pub fn read_config(bytes: &[u8]) -> Result<Config> {
    let m = read_metadata(bytes, FORMAT, "checkpoint")?;
    let get = |k: &str| {
        m.get(k).ok_or_else(|| {
            Error::Checkpoint(format!("metadata lacks `{k}`: not a maddpg-e checkpoint"))
        })
    };
    let cfg = Config::from_json(get("config")?)
        .map_err(|e| Error::Checkpoint(format!("its config is invalid: {e}")))?;
    // The sizes follow from the config's world; a file whose sizes disagree with it was not
    // written by this program.
    for (k, want) in [
        ("obs_dim", obs_dim(cfg.team())),
        ("act_dim", ACT_DIM),
        ("chasers", cfg.world.chasers),
    ] {
        let have = get(k)?;
        if have != &want.to_string() {
            return Err(Error::Checkpoint(format!(
                "{k} is {have}, its config's world expects {want}"
            )));
        }
    }
    Ok(cfg)
}

/// Copies the checkpoint's tensors into `vars`, all or nothing: every name must be present
/// with the same shape and dtype, and the file must hold no other tensor. The caller has
/// checked the file's metadata with [`read_config`] (and its world against the run's).
pub fn load_into(bytes: &[u8], vars: &[(String, Var)]) -> Result<()> {
    let st = SafeTensors::deserialize(bytes)
        .map_err(|e| Error::Checkpoint(format!("corrupt tensor data ({e})")))?;
    let mut tensors = HashMap::new();
    for (name, view) in st.tensors() {
        if view.dtype() != safetensors::Dtype::F32 {
            return Err(Error::Checkpoint(format!(
                "{name} is {:?}, expected F32",
                view.dtype()
            )));
        }
        tensors.insert(
            name,
            candle_core::safetensors::Load::load(&view, &Device::Cpu)?,
        );
    }
    copy_tensors(&tensors, vars)
}

/// Sets every variable of `vars` from the tensor of the same name, all or nothing: each must be
/// present with the same shape, and `tensors` may hold no other name outside `opt.*` and
/// `replay` (a snapshot's optimizer state and buffer).
pub fn copy_tensors(tensors: &HashMap<String, Tensor>, vars: &[(String, Var)]) -> Result<()> {
    let mut staged = Vec::with_capacity(vars.len());
    for (name, var) in vars {
        let t = tensors
            .get(name)
            .ok_or_else(|| Error::Checkpoint(format!("missing tensor {name}")))?;
        if t.dims() != var.dims() {
            return Err(Error::Checkpoint(format!(
                "{name} has shape {:?}, the model needs {:?}",
                t.dims(),
                var.dims()
            )));
        }
        staged.push((var, t));
    }
    if let Some(extra) = tensors.keys().find(|n| {
        !n.starts_with("opt.") && n.as_str() != "replay" && !vars.iter().any(|(v, _)| v == *n)
    }) {
        return Err(Error::Checkpoint(format!(
            "unexpected tensor {extra} (a checkpoint of another algorithm or size?)"
        )));
    }
    for (var, t) in staged {
        var.set(t)?;
    }
    Ok(())
}
