//! `trackride terrain`: generate ISO 8608 random profiles, and analyse a course's PSD.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde_json::json;
use terrain::analysis::{analyse, AnalysisOptions, ProfileAnalysis};
use terrain::{IsoClass, Profile, RandomProfile, Roughness, TerrainError};

use crate::args;
use crate::error::usage;
use crate::output::{check_output_path, AtomicFile};
use crate::plot::{render_svg, thin, Chart, Series, LINE_POINTS};

/// Track gauge of the reference vehicle, m (shared/reference/vehicle-data.md: half-width 1.0795 m).
const DEFAULT_GAUGE: &str = "2.159";

#[derive(Debug, clap::Subcommand)]
pub enum TerrainCommand {
    /// Generate a two-track ISO 8608 random profile (CSV s,z_left,z_right).
    Generate(Box<GenerateArgs>),
    /// PSD of a course (CSV s,z or s,z_left,z_right): Gd(n) table, fitted Gd(n0), class, RMS.
    Psd(PsdArgs),
    /// The two track lines of an ASAM OpenCRG road as a course (CSV s,z_left,z_right).
    ImportCrg(ImportCrgArgs),
}

#[derive(Debug, clap::Args)]
pub struct ImportCrgArgs {
    /// OpenCRG file (.crg, text or binary data).
    file: PathBuf,
    /// Lateral distance between the track centre lines, m.
    #[arg(long, allow_hyphen_values = true)]
    gauge: String,
    /// Lateral offset of the vehicle path from the reference line, m, positive to the left.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    track_offset: String,
    /// Output CSV (s,z_left,z_right; s = u - REFERENCE_LINE_START_U).
    #[arg(long)]
    out: PathBuf,
}

#[derive(Debug, clap::Args)]
#[command(group = clap::ArgGroup::new("roughness").required(true).multiple(false).args(["class", "gd0", "rms"]))]
pub struct GenerateArgs {
    /// ISO 8608 class A to H (Gd(n0) = 16e-6·4^i m³, waviness 2).
    #[arg(long)]
    class: Option<String>,
    /// Gd(n0) in m³ at n0 = 0.1 cycles/m (with --waviness, default 2).
    #[arg(long, allow_hyphen_values = true)]
    gd0: Option<String>,
    /// Target RMS elevation, m, by --rms-definition (with --waviness, default 2). By NRMM's
    /// measure the course holds only the band the measure sees (0.61 to 3.05 m, inside --band);
    /// by the detrended one the whole --band.
    #[arg(long, allow_hyphen_values = true)]
    rms: Option<String>,
    /// What --rms measures: `nrmm` (resampled at 1 ft, wavelengths over 10 ft removed, as NRMM's
    /// ride courses) or `detrended` (about the least-squares line over the whole course).
    #[arg(long = "rms-definition", default_value = "nrmm", requires = "rms")]
    rms_definition: String,
    /// Waviness w of Gd(n) = Gd(n0)·(n/n0)^-w (only with --gd0 or --rms).
    #[arg(long, allow_hyphen_values = true)]
    waviness: Option<String>,
    /// Course length, m.
    #[arg(long, allow_hyphen_values = true)]
    length: String,
    /// Sample spacing, m.
    #[arg(long, allow_hyphen_values = true)]
    dx: String,
    /// Random seed (same seed, same profile).
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    seed: String,
    /// Lateral distance between the track centre lines, m.
    #[arg(long, default_value = DEFAULT_GAUGE, allow_hyphen_values = true)]
    gauge: String,
    /// Synthesised band LOW,HIGH in cycles/m.
    #[arg(long, default_value = "0.01,10", allow_hyphen_values = true)]
    band: String,
    /// Length of the ramp from flat ground into the profile, m.
    #[arg(long, default_value = "10", allow_hyphen_values = true)]
    fade_in: String,
    /// Output CSV (s,z_left,z_right).
    #[arg(long)]
    out: PathBuf,
    /// SVG of the profile and its PSD over the ISO classes.
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Debug, clap::Args)]
pub struct PsdArgs {
    /// Course CSV: s,z or s,z_left,z_right (m).
    file: PathBuf,
    /// PSD table CSV (n,gd_left,gd_right).
    #[arg(long)]
    out: Option<PathBuf>,
    /// SVG of the profile and its PSD over the ISO classes.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print the fitted roughness as JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Welch segment length, m (default: ≥ 100 m, at least 7 segments).
    #[arg(long, allow_hyphen_values = true)]
    segment: Option<String>,
}

pub fn run(cmd: TerrainCommand) -> Result<()> {
    match cmd {
        TerrainCommand::Generate(a) => generate(*a),
        TerrainCommand::Psd(a) => psd(a),
        TerrainCommand::ImportCrg(a) => import_crg(a),
    }
}

fn import_crg(a: ImportCrgArgs) -> Result<()> {
    let gauge = args::positive("--gauge", &a.gauge)?;
    let offset = args::number("--track-offset", &a.track_offset)?;
    check_output_path(&a.out, "--out")?;
    let shown = a.file.display().to_string();
    let bytes = std::fs::read(&a.file).map_err(|e| usage(format!("{shown}: cannot read: {e}")))?;
    let road = scenario::course::parse_crg(&bytes, &shown)?;
    let profile = scenario::course::crg_track_lines(&road, &shown, gauge, offset)?;
    let mut file = AtomicFile::create(&a.out)?;
    writeln!(file, "s,z_left,z_right")?;
    let ds = profile.left.spacing();
    for (i, (l, r)) in profile.left.samples().iter().zip(profile.right.samples()).enumerate() {
        writeln!(file, "{},{l},{r}", i as f64 * ds)?;
    }
    file.commit()
}

fn generate(a: GenerateArgs) -> Result<()> {
    let length = args::positive("--length", &a.length)?;
    let dx = args::positive("--dx", &a.dx)?;
    let gauge = args::positive("--gauge", &a.gauge)?;
    let seed: u64 = a
        .seed
        .trim()
        .parse()
        .map_err(|_| usage(format!("--seed: '{}' is not a non-negative integer", a.seed)))?;
    let band = args::list_of("--band", &a.band, 2)?;
    let fade_in = args::non_negative("--fade-in", &a.fade_in)?;
    let waviness = match &a.waviness {
        Some(text) => {
            if a.class.is_some() {
                return Err(usage("--waviness: ISO 8608 classes have waviness 2; use --gd0 with --waviness"));
            }
            args::positive("--waviness", text)?
        }
        None => 2.0,
    };
    let roughness = if let Some(text) = &a.class {
        let class: IsoClass =
            text.parse().map_err(|_| usage(format!("--class: '{text}' is not a class A to H")))?;
        Roughness::Class { class }
    } else if let Some(text) = &a.gd0 {
        Roughness::Spectrum { gd0: args::positive("--gd0", text)?, waviness }
    } else {
        let text = a.rms.as_deref().expect("clap requires one of --class, --gd0, --rms");
        let definition = rms_definition("--rms-definition", &a.rms_definition)?;
        Roughness::Rms { rms: args::positive("--rms", text)?, waviness, definition }
    };
    let spec = RandomProfile {
        band_low: band[0],
        band_high: band[1],
        fade_in,
        seed,
        ..RandomProfile::new(roughness)
    };
    spec.validate().map_err(|e| flag_error(e, "generate"))?;
    check_output_path(&a.out, "--out")?;
    if let Some(plot) = &a.plot {
        check_output_path(plot, "--plot")?;
    }
    let profile = spec.generate(gauge, length, dx).map_err(|e| flag_error(e, "generate"))?;

    let mut file = AtomicFile::create(&a.out)?;
    writeln!(file, "s,z_left,z_right")?;
    let (left, right) = (profile.left.samples(), profile.right.samples());
    for (i, (l, r)) in left.iter().zip(right).enumerate() {
        writeln!(file, "{},{l},{r}", i as f64 * dx)?;
    }
    if let Some(plot) = &a.plot {
        let analysis = analyse(&profile, &AnalysisOptions::default()).ok();
        let title = format!("{} (seed {seed})", describe(&roughness));
        let svg = figure(&profile, analysis.as_ref(), &title)?;
        let mut plot_file = AtomicFile::create(plot)?;
        plot_file.write_all(svg.as_bytes())?;
        file.commit()?;
        plot_file.commit()?;
    } else {
        file.commit()?;
    }
    Ok(())
}

fn describe(roughness: &Roughness) -> String {
    match roughness {
        Roughness::Class { class } => format!("ISO 8608 class {class}"),
        Roughness::Spectrum { gd0, waviness } => format!("Gd(n0) = {gd0:.3e} m³, w = {waviness}"),
        Roughness::Rms { rms, waviness, definition } => {
            format!("{} RMS {rms} m, w = {waviness}", definition.name())
        }
    }
}

/// The RMS definition named by `flag`'s value.
pub fn rms_definition(flag: &str, name: &str) -> Result<terrain::RmsDefinition> {
    terrain::RmsDefinition::from_name(name.trim())
        .ok_or_else(|| usage(format!("{flag}: expected one of nrmm, detrended, got '{name}'")))
}

/// Maps a library parameter name to its flag.
fn flag_error(err: TerrainError, context: &str) -> anyhow::Error {
    match err {
        TerrainError::Invalid { field, reason } => {
            let flag = match field.as_str() {
                "band_low" | "band_high" => "--band".to_string(),
                "fade_in" => "--fade-in".to_string(),
                "ds" => "--dx".to_string(),
                "segment_len" => "--segment".to_string(),
                other => format!("--{}", other.replace('_', "-")),
            };
            usage(format!("{flag}: {reason}"))
        }
        other => usage(format!("{context}: {other}")),
    }
}

fn psd(a: PsdArgs) -> Result<()> {
    let segment_m = a.segment.as_deref().map(|t| args::positive("--segment", t)).transpose()?;
    if let Some(out) = &a.out {
        check_output_path(out, "--out")?;
    }
    if let Some(plot) = &a.plot {
        check_output_path(plot, "--plot")?;
    }
    let name = a.file.display().to_string();
    let text = std::fs::read_to_string(&a.file).map_err(|e| usage(format!("{name}: cannot read: {e}")))?;
    let profile = terrain::import::parse_csv(&text, 1.0).map_err(|e| match e {
        TerrainError::Csv { line, reason } => usage(format!("{name}:{line}: {reason}")),
        other => usage(format!("{name}: {other}")),
    })?;
    let ds = profile.left.spacing();
    let options = AnalysisOptions {
        segment_len: segment_m.map(|m| ((m / ds).round() as usize).max(4)),
        ..Default::default()
    };
    let analysis = analyse(&profile, &options).map_err(|e| match e {
        TerrainError::Invalid { field, reason } if field == "segment_len" => {
            usage(format!("{}: {reason}", if a.segment.is_some() { "--segment" } else { name.as_str() }))
        }
        other => usage(format!("{name}: {other}")),
    })?;

    let mut table = None;
    if let Some(out) = &a.out {
        let mut file = AtomicFile::create(out)?;
        writeln!(file, "n,gd_left,gd_right")?;
        for k in 1..analysis.frequencies.len() {
            writeln!(file, "{},{},{}", analysis.frequencies[k], analysis.gd_left[k], analysis.gd_right[k])?;
        }
        table = Some(file);
    }
    let mut svg_file = None;
    if let Some(plot) = &a.plot {
        let title =
            Path::new(&a.file).file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or(name.clone());
        let svg = figure(&profile, Some(&analysis), &title)?;
        let mut file = AtomicFile::create(plot)?;
        file.write_all(svg.as_bytes())?;
        svg_file = Some(file);
    }
    if let Some(file) = table {
        file.commit().context("writing --out")?;
    }
    if let Some(file) = svg_file {
        file.commit().context("writing --plot")?;
    }
    if a.json {
        crate::output::print_json(&summary_json(&analysis, ds))?;
    } else {
        print!("{}", summary_text(&analysis, ds));
    }
    Ok(())
}

fn summary_json(a: &ProfileAnalysis, ds: f64) -> serde_json::Value {
    let (gd0, class) = a.combined();
    json!({
        "gd0": gd0,
        "class": class.to_string(),
        "n0": terrain::iso8608::N0,
        "segments": a.segments,
        "segment_length": a.segment_len as f64 * ds,
        "fit_band": [a.fit_band.0, a.fit_band.1],
        "left": a.left,
        "right": a.right,
    })
}

fn summary_text(a: &ProfileAnalysis, ds: f64) -> String {
    let (gd0, class) = a.combined();
    let mut text = format!(
        "Welch PSD: {} segments of {} m, fit band {}–{} cycles/m\n",
        a.segments,
        a.segment_len as f64 * ds,
        a.fit_band.0,
        a.fit_band.1
    );
    for (name, t) in [("left", &a.left), ("right", &a.right)] {
        text += &format!(
            "{name:>5}: Gd(n0) = {:.4e} ± {:.1e} m³ (class {}), waviness {:.3} ± {:.3}, RMS {:.4} m raw, {:.4} m detrended, {} NRMM\n",
            t.gd0,
            t.gd0_standard_error,
            t.class,
            t.waviness,
            t.waviness_standard_error,
            t.rms_raw,
            t.rms_detrended,
            t.rms_nrmm.map_or("n/a (track too short)".to_string(), |v| format!("{v:.4} m"))
        );
    }
    text += &format!(" both: Gd(n0) = {gd0:.4e} m³, ISO 8608 class {class}\n");
    text += "RMS definitions: detrended = about the least-squares line over the whole track; NRMM = \
             resampled every 1 ft (0.3048 m), wavelengths over 10 ft (3.048 m) removed by a zero-phase \
             4th-order Butterworth high pass (docs/terrain.md)\n";
    text
}

/// Elevations against path distance, thinned for plotting with the peaks kept.
fn against_distance(z: &[f64], ds: f64, s0: f64) -> Vec<(f64, f64)> {
    thin(z.iter().enumerate().map(|(i, v)| (s0 + i as f64 * ds, *v)), LINE_POINTS)
}

fn figure(profile: &Profile, analysis: Option<&ProfileAnalysis>, title: &str) -> Result<String> {
    let (l, r) = (&profile.left, &profile.right);
    let mut charts = vec![Chart {
        title: format!("Profile: {title}"),
        x_label: "s (m)".into(),
        y_label: "z (m)".into(),
        series: vec![
            Series::line("left", against_distance(l.samples(), l.spacing(), l.start()), 0),
            Series::line("right", against_distance(r.samples(), r.spacing(), r.start()), 1),
        ],
        ..Default::default()
    }];
    if let Some(a) = analysis {
        let points = |gd: &[f64]| -> Vec<(f64, f64)> {
            (1..a.frequencies.len()).map(|k| (a.frequencies[k], gd[k])).filter(|p| p.1 > 0.0).collect()
        };
        let (n_lo, n_hi) = (a.frequencies[1], a.frequencies[a.frequencies.len() - 1]);
        let mut series =
            vec![Series::line("left", points(&a.gd_left), 0), Series::line("right", points(&a.gd_right), 1)];
        let mut annotations = Vec::new();
        let n0 = terrain::iso8608::N0;
        let line = |gd0: f64, n: f64| gd0 * (n / n0).powi(-2);
        for class in IsoClass::ALL {
            let upper = class.limits().1;
            let label = if class == IsoClass::A { "ISO 8608 class limits" } else { "" };
            series.push(Series::dashed(label, vec![(n_lo, line(upper, n_lo)), (n_hi, line(upper, n_hi))], 7));
            let n_text = (n_lo * n_hi).sqrt().min(n0 * 3.0);
            annotations.push((n_text, line(class.gd0(), n_text), class.to_string()));
        }
        let positive = a.gd_left.iter().chain(&a.gd_right).copied().filter(|v| *v > 0.0);
        let (lo, hi) = positive.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let (left_fit, _) = a.combined();
        series.push(Series::line(
            format!("fit Gd(n0) = {left_fit:.2e} m³"),
            vec![(a.fit_band.0, line(left_fit, a.fit_band.0)), (a.fit_band.1, line(left_fit, a.fit_band.1))],
            2,
        ));
        charts.push(Chart {
            title: "Displacement PSD (Welch, Hann, 50 % overlap)".into(),
            x_label: "n (cycles/m)".into(),
            y_label: "Gd (m³)".into(),
            log_x: true,
            log_y: true,
            series,
            annotations,
            y_range: (lo.is_finite() && hi > 0.0).then_some((lo.max(hi * 1e-12), hi * 10.0)),
        });
    }
    render_svg(&charts, 900, 380)
}
