//! `report.html` of a run: one self-contained page (inline CSS and SVG, no scripts, nothing fetched)
//! with the scenario, the vehicle, the plots and the driver's-seat metrics against their limits.
//!
//! It reads only what the run left in its folder, `timeseries.csv` and `summary.json`, so it can be
//! regenerated for any run folder. The metrics come from the summary's `comfort` section (the shape
//! of `trackride comfort --json`); when a summary has none, they are evaluated here from the
//! timeseries with the same library call.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{anyhow, Context, Result};
use human_load::absorbed_power::NRMM_LIMIT_W;
use human_load::exposure::{
    caution_zone_rms, flat_density, COMFORT_BANDS, EU_ACTION_A8, EU_ACTION_VDV, EU_LIMIT_A8, EU_LIMIT_VDV,
    HGCZ_VDV,
};
use human_load::metrics::{CREST_FACTOR_LIMIT, MTVV_RATIO_LIMIT, VDV_RATIO_LIMIT};
use human_load::shock::NRMM_PEAK_LIMIT_G;
use human_load::spinal::{SED_HIGH_MPA, SED_LOW_MPA};
use human_load::weighting::{weighted_psd, TRANSLATIONAL_BAND_HZ};
use human_load::Weighting;
use serde_json::Value;

use crate::plot::{render_svg, thin_columns, Chart, Series};
use crate::table::Table;

/// Points per plotted series: fewer than [`crate::plot::LINE_POINTS`] because the page inlines
/// every figure.
const PLOT_POINTS: usize = 1500;

/// A traffic-light rating.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rating {
    Green,
    Amber,
    Red,
}

impl Rating {
    fn class(self) -> &'static str {
        match self {
            Rating::Green => "green",
            Rating::Amber => "amber",
            Rating::Red => "red",
        }
    }

    /// Green below `amber_from`, amber up to `red_above`, red beyond.
    pub fn of(value: f64, amber_from: f64, red_above: f64) -> Self {
        if value > red_above {
            Rating::Red
        } else if value >= amber_from {
            Rating::Amber
        } else {
            Rating::Green
        }
    }
}

/// Fraction of a single limit from which a value is rated amber (the margin is spent).
pub const MARGIN: f64 = 0.8;

/// Reads `out_dir/timeseries.csv` and `out_dir/summary.json` and writes `out_dir/report.html`.
pub fn write_run_report(out_dir: &Path) -> Result<()> {
    let html = run_report_html(out_dir)?;
    crate::output::write_atomic(&out_dir.join("report.html"), html.as_bytes())
}

/// Whether the page reads the timeseries column `name`: its plots' (`t`, `s`, the terrain under
/// the tracks, the hull's heave, roll and pitch, the seat's specific force, the road wheels'
/// travel) and the seat's angular velocity the comfort evaluation takes when the summary has none.
/// A run keeping its rows in memory for the page keeps only these.
pub fn reads_column(name: &str) -> bool {
    ["t", "s", "hull_z", "roll", "pitch"].contains(&name)
        || scenario::columns::SEAT_CHANNELS.contains(&name)
        || name.starts_with("terrain")
        || is_travel(name)
}

/// A road wheel's travel column (`wL1_travel`).
fn is_travel(name: &str) -> bool {
    name.starts_with('w') && name.ends_with("_travel")
}

/// Writes `out_dir/report.html` of a run from its timeseries `table` and `summary` in memory,
/// with the page's figures drawn already ([`figures_html`] of `table`).
pub fn write_run_report_with(out_dir: &Path, table: &Table, summary: &Value, figures: &str) -> Result<()> {
    let html = page_html(table, summary, figures)?;
    crate::output::write_atomic(&out_dir.join("report.html"), html.as_bytes())
}

/// The page of [`write_run_report`] as a string.
pub fn run_report_html(out_dir: &Path) -> Result<String> {
    let table = match Table::read_run_timeseries(out_dir)? {
        Some((table, _)) => table,
        None => Table::read(&out_dir.join("timeseries.csv"))?,
    };
    let summary_path = out_dir.join("summary.json");
    let text = std::fs::read_to_string(&summary_path)
        .with_context(|| format!("reading '{}'", summary_path.display()))?;
    let summary: Value =
        serde_json::from_str(&text).with_context(|| format!("'{}' is not JSON", summary_path.display()))?;
    report_html(&table, &summary)
}

/// The page of a run with the timeseries `table` and `summary`.
fn report_html(table: &Table, summary: &Value) -> Result<String> {
    page_html(table, summary, &figures_html(table)?)
}

/// The page's plots of the timeseries `table`, each a figure with its caption: all of the page
/// that does not need the summary.
pub fn figures_html(table: &Table) -> Result<String> {
    let mut figures = String::new();
    for (caption, charts, panel_height) in charts(table)? {
        let svg = render_svg(&charts, 1100, panel_height)?;
        let _ = writeln!(
            figures,
            "<figure>{}<figcaption>{}</figcaption></figure>",
            inline_svg(&svg),
            escape(&caption)
        );
    }
    Ok(figures)
}

/// The page of a run with the timeseries `table`, `summary` and the figures of `table`
/// ([`figures_html`]).
fn page_html(table: &Table, summary: &Value, figures: &str) -> Result<String> {
    let comfort = match summary.get("comfort").filter(|c| c.is_object()) {
        Some(c) => c.clone(),
        None => evaluate_from_table(table)?.unwrap_or(Value::Null),
    };

    let title = summary["scenario_file"].as_str().unwrap_or("trackride run").to_string();
    let mut page = String::new();
    page.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    let _ = writeln!(page, "<title>trackride run: {}</title>", escape(&title));
    page.push_str(STYLE);
    page.push_str("</head>\n<body>\n");
    let _ = writeln!(page, "<h1>trackride run: {}</h1>", escape(&title));
    page.push_str(&run_line(summary));
    page.push_str("<p class=\"run\"><a href=\"view.html\">3D replay of the ride</a> (view.html, beside this page)</p>\n");

    page.push_str("<h2>Driver's seat: metrics and limits</h2>\n");
    page.push_str(LEGEND);
    page.push_str(&metrics_table(&comfort));
    page.push_str(&shocks_table(&comfort));
    page.push_str(&axes_table(&comfort));
    page.push_str(&seat_table(summary));

    page.push_str("<h2>Plots</h2>\n");
    page.push_str(figures);

    page.push_str("<h2>Scenario</h2>\n");
    page.push_str(&json_html(&summary["scenario"]));
    page.push_str("<h2>Vehicle</h2>\n<details open><summary>parameters</summary>\n");
    page.push_str(&json_html(&summary["vehicle"]));
    page.push_str("</details>\n</body>\n</html>\n");
    Ok(page)
}

/// The comfort section computed from the timeseries, when the summary carries none.
fn evaluate_from_table(table: &Table) -> Result<Option<Value>> {
    const NAME: &str = "timeseries.csv";
    let rate = table.sample_rate(NAME, "t")?;
    let col = |c: &str| table.column(NAME, c).map(|v| v.to_vec());
    let (ax, ay, az) = (col("driver_ax")?, col("driver_ay")?, col("driver_az")?);
    let (wx, wy, wz) = (col("driver_wx").ok(), col("driver_wy").ok(), col("driver_wz").ok());
    let angular = match (wx, wy, wz) {
        (Some(x), Some(y), Some(z)) => Some([x, y, z]),
        _ => None,
    };
    let evaluation = human_load::Evaluation::default();
    scenario::summary::seat_comfort(rate, &[ax, ay, az], angular.as_ref(), &evaluation, &[])
        .map_err(|e| anyhow!("{NAME}: {e}"))
}

fn run_line(summary: &Value) -> String {
    let run = &summary["run"];
    let f = |k: &str| run[k].as_f64().map_or("–".to_string(), |v| format!("{v}"));
    format!(
        "<p class=\"run\">{} s simulated with dt = {} s; {} rows at {} Hz; distance {} m; final speed {} m/s.</p>\n",
        f("duration"),
        f("dt"),
        f("rows"),
        f("output_rate"),
        run["distance"].as_f64().map_or("–".into(), |v| format!("{v:.1}")),
        run["final_speed"].as_f64().map_or("–".into(), |v| format!("{v:.2}")),
    )
}

/// One row of the metrics table.
struct Metric {
    name: String,
    value: Option<f64>,
    unit: &'static str,
    limit: String,
    rating: Option<Rating>,
}

fn metric_rows(comfort: &Value) -> Vec<Metric> {
    let num = |v: &Value| v.as_f64();
    let health = &comfort["health"];
    // every daily figure says what it assumes about the rest of the day
    let assumption = health["daily_assumption"].as_str().unwrap_or("assumes the record repeats all day");
    let daily = |name: String| format!("{name}: {assumption}");
    let mut rows = Vec::new();
    let ap = num(&comfort["absorbed_power_w"]);
    rows.push(Metric {
        name: "Absorbed power, vertical (Pradko & Lee)".into(),
        value: ap,
        unit: "W",
        limit: format!("NRMM ride limit {NRMM_LIMIT_W} W"),
        rating: ap.map(|v| Rating::of(v, MARGIN * NRMM_LIMIT_W, NRMM_LIMIT_W)),
    });
    let peak = num(&comfort["peak_vertical_g"]);
    rows.push(Metric {
        name: "Peak vertical acceleration, 30 Hz low pass".into(),
        value: peak,
        unit: "g",
        limit: format!("NRMM {NRMM_PEAK_LIMIT_G} g"),
        rating: peak.map(|v| Rating::of(v, MARGIN * NRMM_PEAK_LIMIT_G, NRMM_PEAK_LIMIT_G)),
    });
    let sed = num(&comfort["spinal"]["sed_mpa"]);
    rows.push(Metric {
        name: daily("Daily static compression dose S_ed (multiple shocks)".into()),
        value: sed,
        unit: "MPa",
        limit: format!("ISO 2631-5:2004 low risk < {SED_LOW_MPA}, high risk > {SED_HIGH_MPA}"),
        rating: sed.map(|v| Rating::of(v, SED_LOW_MPA, SED_HIGH_MPA)),
    });
    let total = num(&comfort["vibration_total_value"]);
    rows.push(Metric {
        name: format!("Vibration total value (comfort): {}", comfort["comfort"].as_str().unwrap_or("–")),
        value: total,
        unit: "m/s²",
        limit: "ISO 2631-1 C.2.3: < 0.315 not uncomfortable … > 2 extremely uncomfortable".into(),
        // Green up to "a little uncomfortable", red from "very uncomfortable".
        rating: total.map(|v| Rating::of(v, COMFORT_BANDS[2].0, COMFORT_BANDS[4].0)),
    });
    let a8 = num(&health["a8"]);
    rows.push(Metric {
        name: daily(format!("Daily exposure A(8), axis {}", health["dominant_axis"].as_str().unwrap_or("–"))),
        value: a8,
        unit: "m/s²",
        limit: format!("2002/44/EC action {EU_ACTION_A8}, limit {EU_LIMIT_A8}"),
        rating: a8.map(|v| Rating::of(v, EU_ACTION_A8, EU_LIMIT_A8)),
    });
    let vdv = num(&health["vdv_exposure"]);
    rows.push(Metric {
        name: daily("Daily VDV".into()),
        value: vdv,
        unit: "m/s^1.75",
        limit: format!("2002/44/EC action {EU_ACTION_VDV}, limit {EU_LIMIT_VDV}"),
        rating: vdv.map(|v| Rating::of(v, EU_ACTION_VDV, EU_LIMIT_VDV)),
    });
    let exposure = num(&health["exposure_s"]).unwrap_or(human_load::exposure::EIGHT_HOURS_S);
    let (lo, hi) = caution_zone_rms(exposure);
    let kaw = num(&health["weighted_rms"]);
    rows.push(Metric {
        name: daily(format!("Health: k·a_w for {:.1} h a day", exposure / 3600.0)),
        value: kaw,
        unit: "m/s²",
        limit: format!("ISO 2631-1 B.3.1 caution zone {lo:.3}–{hi:.3}"),
        rating: kaw.map(|v| Rating::of(v, lo, hi)),
    });
    rows.push(Metric {
        name: "Health: VDV of the record".into(),
        value: num(&health["vdv"]),
        unit: "m/s^1.75",
        limit: format!("ISO 2631-1 B.3.1 caution zone {}–{}", HGCZ_VDV.0, HGCZ_VDV.1),
        rating: num(&health["vdv"]).map(|v| Rating::of(v, HGCZ_VDV.0, HGCZ_VDV.1)),
    });
    rows.push(Metric {
        name: "Motion sickness dose value (z, Wf)".into(),
        value: num(&comfort["motion_sickness_dose_value"]),
        unit: "m/s^1.5",
        limit: "ISO 2631-1 Annex D (no limit)".into(),
        rating: None,
    });
    rows
}

fn metrics_table(comfort: &Value) -> String {
    let mut s = String::from(
        "<table class=\"metrics\">\n<tr><th>metric</th><th>value</th><th>unit</th><th>limit</th></tr>\n",
    );
    for m in metric_rows(comfort) {
        let class = m.rating.map_or("", Rating::class);
        let _ = writeln!(
            s,
            "<tr class=\"{class}\"><td>{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>",
            escape(&m.name),
            m.value.map_or("–".into(), format_value),
            m.unit,
            escape(&m.limit)
        );
    }
    s.push_str("</table>\n");
    s
}

/// The shocks one by one, as they are (`comfort.shocks`), not scaled to a day.
fn shocks_table(comfort: &Value) -> String {
    let Some(shocks) = comfort["shocks"].as_array().filter(|s| !s.is_empty()) else {
        return String::new();
    };
    let mut s = String::from(
        "<h3>Shocks, each as it is (not scaled to a day)</h3>\n<table class=\"metrics\">\n<tr><th>event</th>\
         <th>time (s)</th><th>peak a_z, 30 Hz low pass (g)</th><th>D_z (m/s²)</th>\
         <th>compression dose (MPa)</th></tr>\n",
    );
    for e in shocks {
        let cell = |k: &str| e[k].as_f64().map_or("–".into(), format_value);
        let peak = e["peak_vertical_g"].as_f64();
        let class = peak.map_or("", |g| Rating::of(g, MARGIN * NRMM_PEAK_LIMIT_G, NRMM_PEAK_LIMIT_G).class());
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num {class}\">{}</td>\
             <td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            escape(e["label"].as_str().unwrap_or("–")),
            cell("time_s"),
            cell("peak_vertical_g"),
            e["acceleration_dose"]["z"].as_f64().map_or("–".into(), format_value),
            cell("compression_dose_mpa"),
        );
    }
    let _ = writeln!(
        s,
        "</table>\n<p class=\"note\">Peak against the NRMM {NRMM_PEAK_LIMIT_G} g limit; D_z and the dose are \
         ISO 2631-5:2004 over the event's window alone.</p>"
    );
    s
}

fn axes_table(comfort: &Value) -> String {
    let mut s = String::from(
        "<h3>Per axis (ISO 2631-1, comfort factors)</h3>\n<table class=\"metrics\">\n<tr><th>axis</th>\
         <th>weighting</th><th>a_w (m/s²)</th><th>VDV (m/s^1.75)</th><th>MTVV (m/s²)</th>\
         <th>crest factor</th><th>MTVV / a_w</th><th>VDV / (a_w T^¼)</th></tr>\n",
    );
    let mut rows: Vec<(String, &Value)> = Vec::new();
    for axis in ["x", "y", "z"] {
        rows.push((axis.to_string(), &comfort["axes"][axis]));
    }
    if comfort["rotation"].is_object() {
        for axis in ["x", "y", "z"] {
            rows.push((format!("r{axis}"), &comfort["rotation"][axis]));
        }
    }
    for (axis, m) in rows {
        if !m.is_object() {
            continue;
        }
        let cell = |k: &str| m[k].as_f64().map_or("–".into(), format_value);
        let rated = |k: &str, limit: f64| {
            let class = m[k].as_f64().map_or("", |v| if v > limit { "amber" } else { "green" });
            format!("<td class=\"num {class}\">{}</td>", cell(k))
        };
        let _ = writeln!(
            s,
            "<tr><td>{axis}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
             <td class=\"num\">{}</td>{}{}{}</tr>",
            escape(m["weighting"].as_str().unwrap_or("–")),
            cell("weighted_rms"),
            cell("vdv"),
            cell("mtvv"),
            rated("crest_factor", CREST_FACTOR_LIMIT),
            rated("mtvv_ratio", MTVV_RATIO_LIMIT),
            rated("vdv_ratio", VDV_RATIO_LIMIT),
        );
    }
    let _ = writeln!(
        s,
        "</table>\n<p class=\"note\">Amber ratios call for the additional methods of ISO 2631-1 6.3 \
         (crest factor &gt; {CREST_FACTOR_LIMIT}, MTVV ratio &gt; {MTVV_RATIO_LIMIT}, VDV ratio &gt; {VDV_RATIO_LIMIT}).</p>"
    );
    s
}

fn seat_table(summary: &Value) -> String {
    let seat = &summary["seat"];
    if !seat.is_object() {
        return String::new();
    }
    let mut s = String::from(
        "<h3>Seat channels (unweighted)</h3>\n<table class=\"metrics\">\n<tr><th>channel</th>\
         <th>peak</th><th>r.m.s.</th><th>mean</th><th>std</th></tr>\n",
    );
    if let Some(map) = seat.as_object() {
        for (name, v) in map {
            let cell = |k: &str| v[k].as_f64().map_or("–".into(), format_value);
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{}</td></tr>",
                escape(name),
                cell("peak"),
                cell("rms"),
                cell("mean"),
                cell("std")
            );
        }
    }
    s.push_str("</table>\n<p class=\"note\">Accelerations in m/s² (specific force; z reads +9.81 at rest), angular velocities in rad/s.</p>\n");
    s
}

fn format_value(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.3e}")
    }
}

/// `y` against `x` thinned to [`PLOT_POINTS`], peaks kept.
fn thinned(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    thin_columns(x, y, PLOT_POINTS)
}

/// Figures of the page: (caption, panels, panel height).
fn charts(table: &Table) -> Result<Vec<(String, Vec<Chart>, u32)>> {
    const NAME: &str = "timeseries.csv";
    let col = |c: &str| table.column(NAME, c);
    let t = col("t")?;
    let mut figures = Vec::new();

    let terrain: Vec<&String> = table.headers.iter().filter(|h| h.starts_with("terrain")).collect();
    if !terrain.is_empty() && table.has("s") {
        let s = col("s")?;
        let series = terrain
            .iter()
            .enumerate()
            .map(|(i, h)| Series::line(h.as_str(), thinned(s, col(h).unwrap_or(&[])), i))
            .collect();
        figures.push((
            "Terrain under the tracks".to_string(),
            vec![Chart {
                title: "Terrain elevation under the tracks".into(),
                x_label: "path distance s (m)".into(),
                y_label: "elevation (m)".into(),
                series,
                ..Chart::default()
            }],
            300,
        ));
    }

    let mut hull = Vec::new();
    if table.has("hull_z") {
        hull.push(Chart {
            title: "Hull heave".into(),
            x_label: "time (s)".into(),
            y_label: "hull_z (m)".into(),
            series: vec![Series::line("hull_z", thinned(t, col("hull_z")?), 0)],
            ..Chart::default()
        });
    }
    let angles: Vec<Series> = ["roll", "pitch"]
        .iter()
        .enumerate()
        .filter(|(_, c)| table.has(c))
        .map(|(i, c)| {
            let deg: Vec<f64> = col(c).unwrap_or(&[]).iter().map(|r| r.to_degrees()).collect();
            Series::line(*c, thinned(t, &deg), i + 1)
        })
        .collect();
    if !angles.is_empty() {
        hull.push(Chart {
            title: "Hull roll and pitch".into(),
            x_label: "time (s)".into(),
            y_label: "angle (deg)".into(),
            series: angles,
            ..Chart::default()
        });
    }
    if !hull.is_empty() {
        figures.push(("Hull motion".to_string(), hull, 260));
    }

    let seat: Vec<Chart> = ["driver_ax", "driver_ay", "driver_az"]
        .iter()
        .enumerate()
        .filter(|(_, c)| table.has(c))
        .map(|(i, c)| Chart {
            title: format!("Seat {c}"),
            x_label: "time (s)".into(),
            y_label: format!("{c} (m/s²)"),
            series: vec![Series::line(*c, thinned(t, col(c).unwrap_or(&[])), i)],
            ..Chart::default()
        })
        .collect();
    if !seat.is_empty() {
        figures.push(("Driver's-seat specific force in the hull frame".to_string(), seat, 220));
    }

    if let Some(psd) = weighted_psd_chart(table)? {
        figures.push((
            "Weighted seat acceleration PSDs (Wd on x, y; Wk on z). The dashed lines are the flat \
             density that over 0.5–80 Hz gives the a_w of each ISO 2631-1 comfort band edge."
                .to_string(),
            vec![psd],
            420,
        ));
    }

    let travel: Vec<Series> = table
        .headers
        .iter()
        .filter(|h| is_travel(h))
        .enumerate()
        .map(|(i, h)| {
            let label = h.trim_start_matches('w').trim_end_matches("_travel");
            Series::line(label, thinned(t, col(h).unwrap_or(&[])), i)
        })
        .collect();
    if !travel.is_empty() {
        figures.push((
            "Road-wheel travel (L = left, R = right, 1 = front)".to_string(),
            vec![Chart {
                title: "Road-wheel travel".into(),
                x_label: "time (s)".into(),
                y_label: "travel (m)".into(),
                series: travel,
                ..Chart::default()
            }],
            360,
        ));
    }
    Ok(figures)
}

/// Welch PSDs of the weighted seat accelerations with the comfort band references, or `None` when
/// the record is too short or too slowly sampled for the weightings.
fn weighted_psd_chart(table: &Table) -> Result<Option<Chart>> {
    const NAME: &str = "timeseries.csv";
    let rate = match table.sample_rate(NAME, "t") {
        Ok(r) => r,
        Err(_) => return Ok(None),
    };
    if rate < Weighting::Wk.min_rate_hz() {
        return Ok(None);
    }
    let mut series = Vec::new();
    let band = (TRANSLATIONAL_BAND_HZ.0, (0.5 * rate).min(TRANSLATIONAL_BAND_HZ.1));
    for (i, (c, w)) in
        [("driver_ax", Weighting::Wd), ("driver_ay", Weighting::Wd), ("driver_az", Weighting::Wk)]
            .iter()
            .enumerate()
    {
        if !table.has(c) {
            continue;
        }
        let x = table.column(NAME, c)?;
        let points = weighted_psd(x, rate, *w).map_err(|e| anyhow!("{c}: {e}"))?.unwrap_or_default();
        if !points.is_empty() {
            series.push(Series::line(format!("{c} ({})", w.name()), points, i));
        }
    }
    if series.is_empty() {
        return Ok(None);
    }
    // the lower edge of every band above "not uncomfortable"
    for (k, (a, _, label)) in COMFORT_BANDS.iter().skip(1).enumerate() {
        let level = flat_density(*a, band);
        series.push(Series::dashed(
            format!("{a} m/s²: {label}"),
            vec![(band.0, level), (band.1, level)],
            3 + k,
        ));
    }
    Ok(Some(Chart {
        title: "Weighted acceleration PSD against the ISO 2631-1 comfort bands".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "PSD ((m/s²)²/Hz)".into(),
        log_x: true,
        log_y: true,
        series,
        ..Chart::default()
    }))
}

/// The SVG document as an element to inline in HTML (no XML declaration).
fn inline_svg(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

/// A JSON value as nested HTML tables.
fn json_html(v: &Value) -> String {
    match v {
        Value::Object(map) if !map.is_empty() => {
            let mut s = String::from("<table class=\"kv\">\n");
            for (k, v) in map {
                let _ = writeln!(s, "<tr><th>{}</th><td>{}</td></tr>", escape(k), json_html(v));
            }
            s.push_str("</table>\n");
            s
        }
        Value::Array(items) if items.iter().all(|i| !i.is_object() && !i.is_array()) => {
            escape(&items.iter().map(scalar).collect::<Vec<_>>().join(", "))
        }
        Value::Array(items) => items.iter().map(json_html).collect::<Vec<_>>().join(""),
        other => escape(&scalar(other)),
    }
}

fn scalar(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Null => "–".into(),
        Value::Array(items) => format!("[{}]", items.iter().map(scalar).collect::<Vec<_>>().join(", ")),
        other => other.to_string(),
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

const STYLE: &str = "<style>
body { font-family: system-ui, -apple-system, 'Segoe UI', sans-serif; margin: 24px auto; max-width: 1140px; color: #222; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: 4px; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 8px 0 12px 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #f2f2f2; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.green td, td.green { background: #d8f0d8; }
tr.amber td, td.amber { background: #fbe7b5; }
tr.red td, td.red { background: #f6c6c6; }
table.kv th { font-weight: normal; color: #555; }
figure { margin: 12px 0; }
figcaption { font-size: 0.9em; color: #555; }
p.note, p.legend { font-size: 0.88em; color: #555; }
span.swatch { display: inline-block; width: 1em; height: 1em; vertical-align: middle; border: 1px solid #999; }
svg { max-width: 100%; height: auto; }
</style>
";

const LEGEND: &str = "<p class=\"legend\"><span class=\"swatch\" style=\"background:#d8f0d8\"></span> below the \
action value / caution zone / 80 % of a single limit &nbsp; <span class=\"swatch\" style=\"background:#fbe7b5\"></span> \
between action and limit value, in the caution zone, or within 20 % of a single limit &nbsp; \
<span class=\"swatch\" style=\"background:#f6c6c6\"></span> above the limit value or the caution zone. Comfort: green \
below 0.5 m/s², red from 1.25 m/s² (very uncomfortable).</p>\n";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratings_follow_the_thresholds() {
        assert_eq!(Rating::of(0.4, EU_ACTION_A8, EU_LIMIT_A8), Rating::Green);
        assert_eq!(Rating::of(0.7, EU_ACTION_A8, EU_LIMIT_A8), Rating::Amber);
        assert_eq!(Rating::of(1.2, EU_ACTION_A8, EU_LIMIT_A8), Rating::Red);
    }

    #[test]
    fn escaping_neutralises_markup() {
        assert_eq!(escape("<a href=\"x\">&"), "&lt;a href=&quot;x&quot;&gt;&amp;");
    }
}
