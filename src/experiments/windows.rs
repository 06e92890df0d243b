//! The learners' windows of a run: the training episodes' own success in every window of
//! [`WINDOW`] episodes after the last demonstration, as the page's rolling success shows it
//! (the page's Chromium goal reads them).

/// The success that counts: a seed's greedy success, or a learners' window, at 60 %.
pub const SOLVED: f64 = 0.6;

/// The learners' windows of one run (see [`learners_windows`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Windows {
    /// The (1-based) episode whose window first reached [`SOLVED`]; NaN if none did.
    pub first: f64,
    /// The lowest window from `first` on; NaN if none reached it.
    pub low_after: f64,
    /// The last window; NaN with fewer than [`WINDOW`] learners' episodes.
    pub last: f64,
}

impl Windows {
    /// Unknown: a run from before the figure.
    pub const UNKNOWN: Windows = Windows {
        first: f64::NAN,
        low_after: f64::NAN,
        last: f64::NAN,
    };

    /// Whether a window reached [`SOLVED`] and none fell below it after.
    pub fn held(&self) -> bool {
        !self.first.is_nan() && self.low_after >= SOLVED
    }

    /// The windows as `summary.json` keeps them (null for NaN).
    pub fn to_json(&self) -> serde_json::Value {
        let v = |x: f64| {
            if x.is_nan() {
                serde_json::Value::Null
            } else {
                x.into()
            }
        };
        serde_json::json!({"first_60": v(self.first), "low_after": v(self.low_after), "last": v(self.last)})
    }

    /// Read back from [`Windows::to_json`]'s value; unknown where it is missing.
    pub fn from_json(v: &serde_json::Value) -> Windows {
        let get = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
        Windows {
            first: get("first_60"),
            low_after: get("low_after"),
            last: get("last"),
        }
    }
}

/// The width of a learners' window, in episodes (the page's rolling success).
pub const WINDOW: usize = 100;

/// The learners' windows of a run whose episodes succeeded as `success` says, the first `start`
/// of them demonstrations (`train.demo_episodes`): the share of successes in every window of
/// [`WINDOW`] consecutive episodes that starts at or after `start`.
///
/// ```
/// use maddpg_e::experiments::summary::learners_windows;
/// // 10 demonstrations, then 100 failures and 150 successes: the window ending at episode
/// // 170 (1-based) holds 60 successes (episodes 111-170) and is the first at 60 %.
/// let mut s = vec![true; 10];
/// s.extend(vec![false; 100]);
/// s.extend(vec![true; 150]);
/// let w = learners_windows(&s, 10);
/// assert_eq!((w.first, w.low_after, w.last), (170.0, 0.6, 1.0));
/// assert!(w.held());
/// ```
pub fn learners_windows(success: &[bool], start: usize) -> Windows {
    let mut w = Windows::UNKNOWN;
    let mut count = 0usize;
    for i in start..success.len() {
        count += success[i] as usize;
        if i >= start + WINDOW {
            count -= success[i - WINDOW] as usize;
        }
        if i + 1 < start + WINDOW {
            continue;
        }
        let r = count as f64 / WINDOW as f64;
        if w.first.is_nan() && r >= SOLVED {
            (w.first, w.low_after) = ((i + 1) as f64, r);
        }
        if !w.first.is_nan() && r < w.low_after {
            w.low_after = r;
        }
        w.last = r;
    }
    w
}
