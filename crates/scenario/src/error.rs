//! What can go wrong with a scenario: input that is refused (the CLI's exit code 2, a Python
//! `ValueError`) and a run that fails while stepping (exit code 1, a `RuntimeError`).

/// A scenario error; the text is one line naming the file, line and key (or the time of a failed
/// step and what to change).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Bad input: a key, a value, a file line.
    #[error("{0}")]
    Invalid(String),
    /// A run that failed while stepping (divergence, non-finite output).
    #[error("{0}")]
    Failed(String),
}

impl Error {
    pub fn invalid(message: impl Into<String>) -> Self {
        Error::Invalid(message.into())
    }
    pub fn failed(message: impl Into<String>) -> Self {
        Error::Failed(message.into())
    }
}

pub type Result<T> = std::result::Result<T, Error>;
