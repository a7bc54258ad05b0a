//! How the CLI fails: bad input (exit 2, one line naming the flag, key or file line) versus a
//! failure while running (exit 1).

use std::fmt;
use std::process::ExitCode;

/// The user gave something the tool cannot use. Printed as one line; exit code 2.
#[derive(Debug)]
pub struct UsageError(pub String);

impl fmt::Display for UsageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// Shorthand: an `anyhow::Error` carrying a [`UsageError`].
pub fn usage(message: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(UsageError(message.into()))
}

/// Prints the error on one line to stderr and returns the exit code for it.
pub fn report(err: &anyhow::Error) -> ExitCode {
    if let Some(usage) = err.downcast_ref::<UsageError>() {
        eprintln!("error: {usage}");
        return ExitCode::from(2);
    }
    if let Some(scenario::Error::Invalid(message)) = err.downcast_ref::<scenario::Error>() {
        eprintln!("error: {message}");
        return ExitCode::from(2);
    }
    // Context chain on one line: "running scenario: step 1234 at t = 1.234 s: NaN in ...".
    let chain: Vec<String> = err.chain().map(|c| c.to_string()).collect();
    eprintln!("error: {}", chain.join(": "));
    ExitCode::from(1)
}

/// A clap parse error as one line (clap's own rendering spans several), exit code 2.
pub fn report_clap(err: &clap::Error) -> ExitCode {
    let rendered = err.render().to_string();
    let mut lines = rendered.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("invalid arguments").trim_start_matches("error: ");
    // "the following required arguments were not provided:" names the flags on the next line.
    match lines.next().filter(|_| first.ends_with(':')) {
        Some(detail) => eprintln!("error: {first} {detail}"),
        None => eprintln!("error: {first}"),
    }
    ExitCode::from(2)
}
