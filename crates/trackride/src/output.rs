//! Output files that appear whole or not at all: written to a temporary file in the same folder,
//! then renamed into place, so a failed or interrupted run never leaves a truncated result.

use std::borrow::Cow;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::error::usage;

/// Checks, before any work starts, that `path` can be written: its folder exists and it is not a
/// folder itself. `flag` names the option in the error (e.g. `--out`).
pub fn check_output_path(path: &Path, flag: &str) -> Result<()> {
    let parent = parent_dir(path);
    if !parent.is_dir() {
        return Err(usage(format!("{flag}: folder '{}' does not exist", parent.display())));
    }
    if path.is_dir() {
        return Err(usage(format!("{flag}: '{}' is a folder, expected a file name", path.display())));
    }
    Ok(())
}

fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A file being written; it replaces `path` only on [`AtomicFile::commit`]. Dropped uncommitted, it
/// removes its temporary file and leaves any existing `path` untouched.
pub struct AtomicFile {
    path: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    pub fn create(path: &Path) -> Result<Self> {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let temp = parent_dir(path).join(format!(".{name}.{}.tmp", std::process::id()));
        let file = File::create(&temp).with_context(|| format!("creating '{}'", temp.display()))?;
        Ok(Self { path: path.to_path_buf(), temp, writer: Some(BufWriter::with_capacity(1 << 16, file)) })
    }

    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("writer is present until commit")
    }

    /// Flushes and renames the file into place.
    ///
    /// The rename is what makes the file appear whole; it is not forced to the disk first
    /// (`fsync`): that guards against the operating system crashing, which a result file, written
    /// again by running again, does not need, and on the default run it cost as much as the run.
    /// For the same reason a file already at `path` is moved aside and removed rather than renamed
    /// over: ext4 (`auto_da_alloc`) writes a file renamed over another out to the disk within the
    /// rename, 5 to 15 ms for the default run's timeseries. Between the two renames no file is at
    /// `path`; a reader finds the old file whole, none, or the new one whole.
    pub fn commit(mut self) -> Result<()> {
        let writer = self.writer.take().expect("commit once");
        let file = writer.into_inner().map_err(|e| e.into_error()).context("flushing output")?;
        drop(file);
        let aside = self.temp.with_extension("old");
        let moved_aside = fs::rename(&self.path, &aside).is_ok();
        if let Err(e) = fs::rename(&self.temp, &self.path) {
            if moved_aside {
                let _ = fs::rename(&aside, &self.path);
            }
            return Err(e).with_context(|| format!("moving output into place at '{}'", self.path.display()));
        }
        if moved_aside {
            let _ = fs::remove_file(&aside);
        }
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer().write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = fs::remove_file(&self.temp);
        }
    }
}

/// Writes `contents` to `path` atomically.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(contents)?;
    file.commit()
}

/// Files made whole in memory and written later, together ([`Drawn::write`]): what a run draws
/// while its summary is still being evaluated, and writes only once that has succeeded.
#[derive(Debug, Default)]
pub struct Drawn(Vec<(PathBuf, Vec<Cow<'static, str>>)>);

impl Drawn {
    /// `contents`, to go to `path`.
    pub fn add(&mut self, path: PathBuf, contents: String) {
        self.0.push((path, vec![Cow::Owned(contents)]));
    }

    /// The file whose contents are `parts` end to end, to go to `path`.
    pub fn add_parts(&mut self, path: PathBuf, parts: Vec<Cow<'static, str>>) {
        self.0.push((path, parts));
    }

    /// Writes every file atomically, in the order added.
    pub fn write(self) -> Result<()> {
        for (path, parts) in self.0 {
            let mut file = AtomicFile::create(&path)?;
            for part in &parts {
                file.write_all(part.as_bytes())?;
            }
            file.commit()?;
        }
        Ok(())
    }
}

/// Writes `value` as pretty JSON to `path` atomically, or to stdout when `path` is `-`.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    if path.as_os_str() == "-" {
        return print_json(value);
    }
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Pretty JSON and a newline on standard output: what every `--json` flag prints.
pub fn print_json(value: &impl serde::Serialize) -> Result<()> {
    println!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// A commit over an existing file leaves the new contents at its place and nothing else
    /// (neither the old file moved aside nor the temporary one); a file dropped uncommitted leaves
    /// the old contents.
    #[test]
    fn a_commit_replaces_the_file_and_leaves_nothing_beside_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("timeseries.csv");
        write_atomic(&path, b"old\n").unwrap();
        let mut file = AtomicFile::create(&path).unwrap();
        file.write_all(b"new\n").unwrap();
        assert_eq!(names(dir.path()).len(), 2, "the temporary file beside the old one");
        assert_eq!(fs::read(&path).unwrap(), b"old\n", "the old file whole until the commit");
        file.commit().unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new\n");
        assert_eq!(names(dir.path()), ["timeseries.csv"]);

        let mut dropped = AtomicFile::create(&path).unwrap();
        dropped.write_all(b"never\n").unwrap();
        drop(dropped);
        assert_eq!(fs::read(&path).unwrap(), b"new\n");
        assert_eq!(names(dir.path()), ["timeseries.csv"]);
    }
}
