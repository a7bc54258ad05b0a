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

    /// The message about source `name` without the line it names (`name:LINE: ...`, as every
    /// message about a line of a file is written, becomes `name: ...`), for a source whose lines
    /// the user never saw: TOML written out from other data. Every such message names its table
    /// and key after the line.
    pub fn without_line(self, name: &str) -> Self {
        let Error::Invalid(message) = &self else { return self };
        let after_line =
            message.strip_prefix(name).and_then(|rest| rest.strip_prefix(':')).and_then(|after| {
                let digits = after.len() - after.trim_start_matches(|c: char| c.is_ascii_digit()).len();
                after[digits..].strip_prefix(':').filter(|_| digits > 0)
            });
        match after_line {
            Some(rest) => Error::invalid(format!("{name}:{rest}")),
            None => self,
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_message_loses_only_its_own_sources_line() {
        let at_line = Error::invalid("<dict>:12: [motion] speed_kmh: must not be negative, got -15");
        assert_eq!(
            at_line.without_line("<dict>"),
            Error::invalid("<dict>: [motion] speed_kmh: must not be negative, got -15")
        );
        // another file's line, no line, and a failed run stay as they are
        let other = Error::invalid("t.toml:3: [hull] mass: must be positive, got 0");
        assert_eq!(other.clone().without_line("<dict>"), other);
        let lineless = Error::invalid("<dict>: missing key 'duration'");
        assert_eq!(lineless.clone().without_line("<dict>"), lineless);
        let failed = Error::failed("<dict>:3: not a message about a line");
        assert_eq!(failed.clone().without_line("<dict>"), failed);
    }
}
