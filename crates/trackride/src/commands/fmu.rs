//! `trackride fmu export [SCENARIO.toml] --out FILE.fmu`: the scenario as an FMI 2.0
//! co-simulation FMU for Linux 64-bit (docs/fmu.md). The FMU holds modelDescription.xml (from
//! the scenario's columns, [`trackride_fmu::description`]), the library of crate `trackride-fmu`
//! as `binaries/linux64/trackride.so`, and under `resources/` the scenario with the files it
//! names (a vehicle file, a terrain CSV), its paths rewritten to the copies.
//!
//! The scenario is read, checked and built, and the library found, before anything is written;
//! the zip goes to a temporary file beside FILE.fmu and is renamed onto it, so a failure leaves no
//! file.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use scenario::{Loaded, Session};
use trackride_fmu::description::{self, Experiment, MODEL_IDENTIFIER, SCENARIO_FILE};

use crate::error::usage;

/// Overrides where the FMU's library is taken from.
pub const LIBRARY_ENV: &str = "TRACKRIDE_FMU_LIB";
/// The library's file name as cargo writes it into target/<profile>/.
pub const LIBRARY_FILE: &str = "libtrackride_fmu.so";

#[derive(Debug, clap::Subcommand)]
pub enum FmuCommand {
    /// Write a scenario (the built-in default when no file is given) as an FMI 2.0
    /// co-simulation FMU for Linux 64-bit.
    Export(ExportArgs),
}

#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// Scenario file (TOML; keys in docs/scenarios.md). Without it, the built-in default, as
    /// `trackride run` runs it.
    pub scenario: Option<PathBuf>,
    /// The FMU to write (FILE.fmu; its folder must exist).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(command: FmuCommand) -> Result<()> {
    match command {
        FmuCommand::Export(args) => export(&args),
    }
}

/// A file inside the FMU: its path in the zip, its bytes, whether it is executable.
struct Entry {
    name: String,
    bytes: Vec<u8>,
    executable: bool,
}

fn export(args: &ExportArgs) -> Result<()> {
    let loaded = match &args.scenario {
        Some(path) => Loaded::from_file(path)?,
        None => Loaded::builtin()?,
    };
    check_out(&args.out)?;
    let (packed, mut entries) = pack_resources(&loaded)?;
    // the packed scenario is what the FMU will load: it must parse back (its files are the
    // copies, which are the originals', so the original's model is the one the FMU builds)
    Loaded::from_text(&loaded.name, &packed, loaded.base_dir.clone())?;
    let session = Session::new(loaded.clone())?;
    let library = find_library()?;
    let so = std::fs::read(&library)
        .map_err(|e| usage(format!("the FMU library {}: cannot read: {e}", library.display())))?;

    let timing = session.timing();
    let dt = loaded.scenario.dt;
    let experiment = Experiment {
        name: format!("trackride: {}", loaded.name),
        duration: loaded.scenario.duration,
        output_period: timing.decimation as f64 * dt,
    };
    let guid = description::guid(&packed, session.columns());
    let xml = description::model_description(&experiment, session.columns(), &guid);
    entries
        .insert(0, Entry { name: "modelDescription.xml".into(), bytes: xml.into_bytes(), executable: false });
    entries.insert(
        1,
        Entry { name: format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), bytes: so, executable: true },
    );
    entries.insert(
        2,
        Entry { name: format!("resources/{SCENARIO_FILE}"), bytes: packed.into_bytes(), executable: false },
    );
    write_atomically(&args.out, &zip_stored(&entries))
        .with_context(|| format!("writing {}", args.out.display()))?;
    println!("{}: {} outputs, dt = {dt} s, GUID {guid}", args.out.display(), session.columns().len() - 1);
    Ok(())
}

/// `--out` must name a .fmu file in an existing folder, not a folder itself.
fn check_out(out: &Path) -> Result<()> {
    let shown = out.display();
    if out.extension().and_then(|e| e.to_str()) != Some("fmu") {
        return Err(usage(format!("--out: '{shown}' must end in .fmu")));
    }
    if out.is_dir() {
        return Err(usage(format!("--out: '{shown}' is a folder")));
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(usage(format!("--out: folder '{}' does not exist", parent.display())));
    }
    Ok(())
}

/// The scenario as the FMU will read it (its vehicle file and terrain CSV named by their copies
/// under `resources/`), with those copies.
fn pack_resources(loaded: &Loaded) -> Result<(String, Vec<Entry>)> {
    let mut scenario = loaded.scenario.clone();
    let mut entries = Vec::new();
    let mut copy = |what: &str, folder: &str, relative: &Path| -> Result<PathBuf> {
        let source = loaded.base_dir.join(relative);
        let bytes = std::fs::read(&source).map_err(|e| {
            usage(format!("{}: {what}: cannot read '{}': {e}", loaded.name, source.display()))
        })?;
        let file = source.file_name().map(PathBuf::from).unwrap_or_else(|| PathBuf::from(folder));
        let inside = Path::new(folder).join(file);
        entries.push(Entry { name: format!("resources/{}", inside.display()), bytes, executable: false });
        Ok(inside)
    };
    if let Some(file) = &scenario.vehicle.file {
        scenario.vehicle.file = Some(copy("[vehicle] file", "vehicle", file)?);
    }
    if scenario.terrain.kind == "file" {
        if let Some(path) = &scenario.terrain.path {
            scenario.terrain.path = Some(copy("[terrain] path", "terrain", path)?);
        }
    }
    let text = toml::to_string(&scenario).context("writing the FMU's scenario")?;
    let header = format!("# {} as packed by `trackride fmu export`\n", loaded.name.replace('\n', " "));
    Ok((header + &text, entries))
}

/// The library of crate `trackride-fmu`: `$TRACKRIDE_FMU_LIB`, else libtrackride_fmu.so beside
/// this executable (where cargo puts both).
fn find_library() -> Result<PathBuf> {
    if let Some(path) = std::env::var_os(LIBRARY_ENV) {
        let path = PathBuf::from(path);
        if !path.is_file() {
            return Err(usage(format!("{LIBRARY_ENV}: '{}' is not a file", path.display())));
        }
        return Ok(path);
    }
    let exe = std::env::current_exe().context("finding the trackride executable")?;
    let beside = exe.parent().map(|d| d.join(LIBRARY_FILE)).unwrap_or_else(|| PathBuf::from(LIBRARY_FILE));
    if !beside.is_file() {
        return Err(usage(format!(
            "the FMU library {} is missing: build it with `cargo build --release -p trackride-fmu` \
             (next to the trackride binary) or set {LIBRARY_ENV} to it",
            beside.display()
        )));
    }
    Ok(beside)
}

/// Writes `bytes` to a temporary file in `out`'s folder, then renames it onto `out`; on failure
/// the temporary file is removed.
fn write_atomically(out: &Path, bytes: &[u8]) -> Result<()> {
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temp = out.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let written = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&temp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&temp, out)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    Ok(written?)
}

/// A zip archive of `entries`, stored (not compressed: every unzip and FMI importer reads it, and
/// the library, the bulk, compresses little), dated 1980-01-01 so that an export is reproducible.
fn zip_stored(entries: &[Entry]) -> Vec<u8> {
    const DOS_TIME: u16 = 0;
    const DOS_DATE: u16 = (1 << 5) | 1;
    // general purpose flag bit 11: names are UTF-8
    const UTF8: u16 = 1 << 11;
    let mut out = Vec::new();
    let mut central = Vec::new();
    for e in entries {
        let offset = out.len() as u32;
        let crc = crc32fast::hash(&e.bytes);
        let size = e.bytes.len() as u32;
        let name = e.name.as_bytes();
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        for v in [20u16, UTF8, 0, DOS_TIME, DOS_DATE] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for v in [crc, size, size] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&(name.len() as u16).to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        out.extend_from_slice(name);
        out.extend_from_slice(&e.bytes);

        let mode: u32 = if e.executable { 0o100755 } else { 0o100644 };
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        // made by: Unix (3), zip 2.0; needed: 2.0
        for v in [(3u16 << 8) | 20, 20, UTF8, 0, DOS_TIME, DOS_DATE] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        for v in [crc, size, size] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        for v in [name.len() as u16, 0, 0, 0, 0] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        central.extend_from_slice(&(mode << 16).to_le_bytes());
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(name);
    }
    let central_offset = out.len() as u32;
    let central_size = central.len() as u32;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    let count = entries.len() as u16;
    for v in [0u16, 0, count, count] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&central_size.to_le_bytes());
    out.extend_from_slice(&central_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The archive's layout: entries, the central directory, the end record pointing at it.
    #[test]
    fn stored_zip_has_its_entries_and_an_end_record() {
        let entries = [
            Entry { name: "a.txt".into(), bytes: b"hello".to_vec(), executable: false },
            Entry { name: "b/c.so".into(), bytes: vec![0; 3], executable: true },
        ];
        let zip = zip_stored(&entries);
        assert_eq!(&zip[..4], &[0x50, 0x4b, 0x03, 0x04]);
        let end = zip.len() - 22;
        assert_eq!(&zip[end..end + 4], &[0x50, 0x4b, 0x05, 0x06]);
        assert_eq!(u16::from_le_bytes([zip[end + 10], zip[end + 11]]), 2);
        let offset = u32::from_le_bytes(zip[end + 16..end + 20].try_into().unwrap()) as usize;
        assert_eq!(&zip[offset..offset + 4], &[0x50, 0x4b, 0x01, 0x02]);
        assert_eq!(&zip[30..35], b"a.txt");
        assert_eq!(&zip[35..40], b"hello");
        assert_eq!(u32::from_le_bytes(zip[14..18].try_into().unwrap()), crc32fast::hash(b"hello"));
    }
}
