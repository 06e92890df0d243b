//! The crate's one error type: every fallible function returns [`Result`].
//!
//! Messages are written for the person who supplied the input: they name the field, the value
//! and what is allowed (`emotion.phi = 1.5 is outside [0, 1]`), so the CLI prints them as they
//! are and the page shows them unchanged.

use std::fmt;

/// What went wrong, by where it came from.
#[derive(Debug)]
pub enum Error {
    /// A configuration value that is missing, of the wrong type, unknown or out of range.
    Config(String),
    /// A caller's input that is not a config: a rollout script, an action, a state.
    Input(String),
    /// A checkpoint that is corrupt or does not fit the model.
    Checkpoint(String),
    /// An error from candle's tensor operations.
    Tensor(candle_core::Error),
    /// An error reading or writing a file.
    Io(std::io::Error),
}

/// `std::result::Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Config(m) => write!(f, "invalid config: {m}"),
            Error::Input(m) => write!(f, "invalid input: {m}"),
            Error::Checkpoint(m) => write!(f, "bad checkpoint: {m}"),
            Error::Tensor(e) => write!(f, "tensor error: {e}"),
            Error::Io(e) => write!(f, "i/o error: {e}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<candle_core::Error> for Error {
    fn from(e: candle_core::Error) -> Self {
        Error::Tensor(e)
    }
}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Io(e)
    }
}

/// Parses JSON into `T`, naming the path of the value that serde refused
/// (`emotion.phi: invalid type: string "x", expected f64`), without serde_json's position.
pub(crate) fn from_json_with_path<T: serde::de::DeserializeOwned>(
    text: &str,
    wrap: fn(String) -> Error,
) -> Result<T> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = without_position(&e.into_inner());
        if path.is_empty() || path == "." {
            wrap(inner)
        } else {
            wrap(format!("{path}: {inner}"))
        }
    })
}

/// serde_json's message without its ` at line L column C` suffix: a person reads the field's
/// path, not a position in JSON they may never have seen (a URL, a `--set`).
fn without_position(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(at) if e.line() > 0 => text[..at].to_string(),
        _ => text,
    }
}
