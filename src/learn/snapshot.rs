//! Snapshots: the whole state of a training run between two episodes, so that a run stopped at
//! any point continues from its last snapshot and gives the same `episodes.csv` byte for byte.
//!
//! A snapshot is a safetensors file (the format of [`crate::learn::checkpoint`]): every network and
//! target network by its checkpoint name, Adam's moments (`opt.<actor|critic|icm>.<k>`), the replay
//! buffer's records as one `[len, record]` tensor (`replay`; a learned target's as `prey.replay`),
//! and in the metadata the config and a [`State`] as JSON (episode, steps, update rounds, the RNG's
//! position, the emotion module's H, m and C, the optimizers' step counts). Nothing of a running
//! episode is saved: [`crate::learn::trainer::Trainer`] snapshots only between episodes.
//!
//! ```
//! use maddpg_e::config::Config;
//! use maddpg_e::trainer::Trainer;
//! let mut cfg = Config::preset("touch").unwrap();
//! cfg.train.episodes = 4;
//! let (mut a, mut b) = (Trainer::new(cfg.clone()).unwrap(), Trainer::new(cfg).unwrap());
//! a.run_episode().unwrap();
//! let mut c = Trainer::restore(&a.snapshot().unwrap()).unwrap();
//! while !a.finished() { a.run(100).unwrap(); }
//! while !c.finished() { c.run(100).unwrap(); }
//! while !b.finished() { b.run(100).unwrap(); }
//! // Rows as CSV lines: the losses are NaN before the first update, and NaN != NaN.
//! let lines = |t: &mut Trainer| t.take_rows().iter().map(|r| r.csv_line()).collect::<Vec<_>>();
//! let (ra, rb, rc) = (lines(&mut a), lines(&mut b), lines(&mut c));
//! assert_eq!(ra, rb);
//! assert_eq!(rc, rb[1..]); // the restored run continues with episode 2
//! ```

use std::borrow::Cow;
use std::collections::HashMap;

use candle_core::{Device, Tensor, Var};
use safetensors::{Dtype, SafeTensors, View};
use serde::{Deserialize, Serialize};

use crate::config::Config;
use crate::env::emotion::EmotionState;
use crate::error::{Error, Result};
use crate::rng::RngState;

/// The metadata's format tag.
pub const FORMAT: &str = "maddpg-e-snapshot/1";

/// The scalar state of a run between two episodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Episodes finished.
    pub episode: usize,
    pub total_steps: usize,
    pub updates: usize,
    pub rng: RngState,
    pub emotion: EmotionState,
    /// The replay slot written next.
    pub replay_next: usize,
    /// Replay records kept for the whole run (`train.demo_bc`'s demonstrations; 0 without).
    #[serde(default)]
    pub replay_kept: usize,
    /// The learned target's replay slot written next (0 without one).
    #[serde(default)]
    pub prey_replay_next: usize,
    /// Adam's step count per optimizer (`actor`, `critic`, `icm`).
    pub opt_steps: Vec<(String, usize)>,
}

/// What goes into a snapshot, borrowed from the trainer.
pub struct Parts<'a> {
    pub cfg: &'a Config,
    pub state: State,
    /// Every learned parameter by checkpoint name.
    pub vars: Vec<(String, Var)>,
    /// Each optimizer's moments in its own order.
    pub moments: Vec<(String, Vec<Tensor>)>,
    /// The replay buffer's records, flat, and the floats of one record.
    pub replay: (&'a [f32], usize),
    /// The learned target's replay records, flat, and the floats of one (`task.target =
    /// learned`).
    pub prey_replay: Option<(&'a [f32], usize)>,
}

/// The tensor that holds the learned target's replay records.
pub const PREY_REPLAY: &str = "prey.replay";

/// A snapshot read back.
pub struct Snapshot {
    pub cfg: Config,
    pub state: State,
    /// Every tensor but the replay buffer, by name.
    pub tensors: HashMap<String, Tensor>,
    pub replay: Vec<f32>,
    /// The learned target's replay records, if the run has one.
    pub prey_replay: Option<Vec<f32>>,
}

impl Snapshot {
    /// The moments of optimizer `name`, in order.
    pub fn moments(&self, name: &str) -> Result<Vec<Tensor>> {
        let prefix = format!("opt.{name}.");
        let mut named: Vec<(&String, &Tensor)> = self
            .tensors
            .iter()
            .filter(|(n, _)| n.starts_with(&prefix))
            .collect();
        if named.is_empty() {
            return Err(Error::Checkpoint(format!(
                "no optimizer moments for {name}"
            )));
        }
        named.sort_by(|a, b| a.0.cmp(b.0)); // names carry zero-padded indices
        Ok(named.into_iter().map(|(_, t)| t.clone()).collect())
    }
}

/// An `f32` tensor for safetensors, its bytes borrowed where possible.
struct F32View<'a> {
    shape: Vec<usize>,
    data: Cow<'a, [f32]>,
}

impl View for &F32View<'_> {
    fn dtype(&self) -> Dtype {
        Dtype::F32
    }
    fn shape(&self) -> &[usize] {
        &self.shape
    }
    fn data(&self) -> Cow<'_, [u8]> {
        // safetensors is little-endian, as are wasm32 and the machines we run on.
        Cow::Borrowed(bytemuck::cast_slice(&self.data))
    }
    fn data_len(&self) -> usize {
        self.data.len() * 4
    }
}

fn views<'a>(p: &'a Parts<'a>) -> Result<Vec<(String, F32View<'a>)>> {
    let owned = |t: &Tensor| -> Result<F32View<'a>> {
        Ok(F32View {
            shape: t.dims().to_vec(),
            data: Cow::Owned(t.flatten_all()?.to_vec1::<f32>()?),
        })
    };
    let mut out = Vec::new();
    for (name, v) in &p.vars {
        out.push((name.clone(), owned(v.as_tensor())?));
    }
    for (opt, ms) in &p.moments {
        for (k, t) in ms.iter().enumerate() {
            out.push((format!("opt.{opt}.{k:04}"), owned(t)?));
        }
    }
    let (data, rec) = p.replay;
    out.push((
        "replay".into(),
        F32View {
            shape: vec![data.len() / rec, rec],
            data: Cow::Borrowed(data),
        },
    ));
    if let Some((data, rec)) = p.prey_replay {
        out.push((
            PREY_REPLAY.into(),
            F32View {
                shape: vec![data.len() / rec, rec],
                data: Cow::Borrowed(data),
            },
        ));
    }
    Ok(out)
}

fn metadata(p: &Parts) -> HashMap<String, String> {
    HashMap::from([
        ("format".into(), FORMAT.into()),
        (
            "config".into(),
            serde_json::to_string(p.cfg).expect("a config serialises"),
        ),
        (
            "state".into(),
            serde_json::to_string(&p.state).expect("a state serialises"),
        ),
    ])
}

/// The snapshot as bytes.
pub fn to_bytes(p: &Parts) -> Result<Vec<u8>> {
    let v = views(p)?;
    let refs: Vec<(&str, &F32View)> = v.iter().map(|(n, t)| (n.as_str(), t)).collect();
    safetensors::serialize(refs, Some(metadata(p)))
        .map_err(|e| Error::Checkpoint(format!("cannot serialise a snapshot: {e}")))
}

/// A snapshot written to `path.tmp` but not yet in place: [`Unsynced::commit`] syncs it to the
/// disk and renames it over `path`, so that a crash at any moment leaves either the old
/// snapshot or the new one, never half. The commit needs nothing of the trainer, so it may run on
/// another thread while training goes on (a `paper` run's 470 MB snapshot waits 1-2 s on the
/// disk); until it is done, `path` still holds the previous snapshot.
#[cfg(not(target_arch = "wasm32"))]
pub struct Unsynced {
    pub tmp: std::path::PathBuf,
    path: std::path::PathBuf,
}

#[cfg(not(target_arch = "wasm32"))]
impl Unsynced {
    /// Syncs the file, then renames it over the snapshot's path.
    pub fn commit(self) -> Result<()> {
        std::fs::File::open(&self.tmp)?.sync_all()?;
        std::fs::rename(&self.tmp, &self.path)?;
        Ok(())
    }
}

/// Writes the snapshot to `path.tmp`; [`Unsynced::commit`] puts it in place.
#[cfg(not(target_arch = "wasm32"))]
pub fn write_unsynced(p: &Parts, path: &std::path::Path) -> Result<Unsynced> {
    let tmp = path.with_extension("tmp");
    let v = views(p)?;
    let refs: Vec<(&str, &F32View)> = v.iter().map(|(n, t)| (n.as_str(), t)).collect();
    safetensors::serialize_to_file(refs, Some(metadata(p)), &tmp)
        .map_err(|e| Error::Checkpoint(format!("cannot write {}: {e}", tmp.display())))?;
    Ok(Unsynced {
        tmp,
        path: path.to_path_buf(),
    })
}

/// Reads a snapshot, checking its format; the tensors are checked against a model when they
/// are copied into it.
pub fn from_bytes(bytes: &[u8]) -> Result<Snapshot> {
    let m = crate::learn::checkpoint::read_metadata(bytes, FORMAT, "snapshot")?;
    let get = |k: &str| {
        m.get(k).ok_or_else(|| {
            Error::Checkpoint(format!("metadata lacks `{k}`: not a maddpg-e snapshot"))
        })
    };
    let cfg = Config::from_json(get("config")?)
        .map_err(|e| Error::Checkpoint(format!("its config is invalid: {e}")))?;
    let state: State = serde_json::from_str(get("state")?)
        .map_err(|e| Error::Checkpoint(format!("its state is invalid: {e}")))?;
    let st = SafeTensors::deserialize(bytes)
        .map_err(|e| Error::Checkpoint(format!("corrupt tensor data ({e})")))?;
    let mut tensors = HashMap::new();
    let mut replay = Vec::new();
    let mut prey_replay = None;
    for (name, view) in st.tensors() {
        if view.dtype() != Dtype::F32 {
            return Err(Error::Checkpoint(format!(
                "{name} is {:?}, expected F32",
                view.dtype()
            )));
        }
        let data: Vec<f32> = bytemuck::pod_collect_to_vec(view.data());
        if name == "replay" {
            replay = data;
        } else if name == PREY_REPLAY {
            prey_replay = Some(data);
        } else {
            let t = Tensor::from_vec(data, view.shape(), &Device::Cpu)?;
            tensors.insert(name, t);
        }
    }
    Ok(Snapshot {
        cfg,
        state,
        tensors,
        replay,
        prey_replay,
    })
}
