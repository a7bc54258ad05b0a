//! ASAM OpenCRG road surfaces: the regular (u, v) elevation grid of a `.crg` file, read from its
//! bytes, and the two track lines a vehicle drives on it.
//!
//! Supported, after the OpenCRG user manual (ASAM OpenCRG 1.2): the `$CT` comment block; the
//! `$ROAD_CRG` block (`REFERENCE_LINE_START_U`, `_END_U`, `_INCREMENT`, `LONG_SECTION_V_RIGHT`,
//! `_LEFT`, `_INCREMENT`, `REFERENCE_LINE_START_X/Y/PHI/Z`, `_END_Z`, `_START_S`, `_START_B`;
//! other keys are read and ignored); `$ROAD_CRG_OPTS` and `$ROAD_CRG_MODS` blocks (skipped: the
//! grid is used as written); the `$KD_Definition` block with the data formats `#:LRFI` / `#:LDFI`
//! (text, 10 or 20 characters a value, records wrapped on 80-character lines) and `#:KRBI` /
//! `#:KDBI` (big-endian IEEE floats or doubles, records back to back); `U:` virtual channels;
//! `D:` channels `reference line phi` (heading, rad), `reference line slope` and `reference line
//! banking` (m/m), and `long section N` or `long section at v = V` (m). Values that are no number
//! (text) or NaN (binary) mark missing data; `**unused**` reads as 0.
//!
//! Not supported: `$ROAD_CRG_FILE` includes (the library reads no files) and reference lines given
//! as x/y channels.
//!
//! The surface at (u, v) is the grid interpolated bilinearly, plus the reference line elevation
//! (integrated slope, `START_Z` at the start, the closing error to `END_Z` spread linearly along
//! u) plus `banking · v`, as the manual defines it.

use crate::error::TerrainError;
use crate::profile::{Profile, TrackProfile};

/// Why a CRG file could not be used: the 1-based line of the file (for binary data, the line of
/// the `$$$$` marker, with the record named in `reason`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {reason}")]
pub struct CrgError {
    pub line: usize,
    pub reason: String,
}

fn err(line: usize, reason: impl Into<String>) -> CrgError {
    CrgError { line, reason: reason.into() }
}

/// An OpenCRG road: the elevation grid over the reference line's (u, v) coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct CrgRoad {
    /// m, u of the first cross section.
    pub u_start: f64,
    /// m, spacing of the cross sections along u.
    pub u_increment: f64,
    /// m, lateral positions of the long sections, increasing (right to left).
    pub v: Vec<f64>,
    /// m, grid elevations, one cross section after the other (`v.len()` values each); NaN where
    /// the file marks the value missing.
    pub z: Vec<f64>,
    /// m, reference line elevation at each cross section.
    pub z_reference: Vec<f64>,
    /// m/m, banking at each cross section (elevation change per metre of v).
    pub banking: Vec<f64>,
    /// rad, heading of the reference line from cross section i to i + 1 (one fewer than the cross
    /// sections); the start heading repeated when the file has no phi channel.
    pub heading: Vec<f64>,
    /// File line of each cross section's record (the `$$$$` line for binary data), for messages.
    record_lines: Vec<usize>,
    /// Set for binary data: record numbers are named in messages instead of lines.
    binary: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Channel {
    Phi,
    Slope,
    Banking,
    Section,
}

#[derive(Debug, Default)]
struct Header {
    road_crg_line: Option<usize>,
    kd_line: Option<usize>,
    format: Option<(usize, String)>,
    keys: Vec<(String, f64, usize)>,
    channels: Vec<(Channel, usize)>,
    by_position: Vec<(f64, usize)>,
    by_number: Vec<(f64, usize)>,
}

impl Header {
    fn key(&self, name: &str) -> Option<(f64, usize)> {
        self.keys.iter().rev().find(|(k, _, _)| k == name).map(|(_, v, l)| (*v, *l))
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Section {
    None,
    Comment,
    RoadCrg,
    Skipped,
    Definition,
}

/// Parses a CRG file from its bytes (text or binary data).
///
/// ```
/// let text = "$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1.0\nLONG_SECTION_V_INCREMENT = 1.0\n$\n\
///             $KD_Definition\n#:LRFI\nD:long section 1,m\nD:long section 2,m\n$\n$$$$\n\
///             0.0000000 1.0000000\n0.0000000 1.0000000\n";
/// let road = terrain::crg::parse(text.as_bytes()).unwrap();
/// assert_eq!(road.v, vec![-0.5, 0.5]);
/// assert_eq!(road.elevation(0.5, 0.0), 0.5);
/// ```
pub fn parse(bytes: &[u8]) -> Result<CrgRoad, CrgError> {
    let (header, data_line, data) = parse_header(bytes)?;
    build(&header, data_line, data)
}

/// Splits the file at the `$$$$` data marker and reads every header block.
fn parse_header(bytes: &[u8]) -> Result<(Header, usize, &[u8]), CrgError> {
    let mut h = Header::default();
    let mut section = Section::None;
    let mut pos = 0;
    let mut line_no = 0;
    while pos < bytes.len() {
        let end = bytes[pos..].iter().position(|b| *b == b'\n').map_or(bytes.len(), |i| pos + i);
        let raw = &bytes[pos..end];
        pos = (end + 1).min(bytes.len());
        line_no += 1;
        let text: String = raw.iter().map(|b| *b as char).collect();
        let line = text.trim_end_matches(['\r', ' ', '\t']);
        if line.starts_with("$$$$") {
            if h.road_crg_line.is_none() {
                return Err(err(line_no, "no $ROAD_CRG block before the data"));
            }
            if h.kd_line.is_none() {
                return Err(err(line_no, "no $KD_Definition block before the data"));
            }
            return Ok((h, line_no, &bytes[pos.min(bytes.len())..]));
        }
        if let Some(tag) = line.strip_prefix('$') {
            let tag = tag.split('!').next().unwrap_or("").trim().to_ascii_uppercase();
            section = match tag.as_str() {
                "" => Section::None,
                "CT" => Section::Comment,
                "ROAD_CRG" => {
                    h.road_crg_line = Some(line_no);
                    Section::RoadCrg
                }
                "ROAD_CRG_OPTS" | "ROAD_CRG_MODS" => Section::Skipped,
                "ROAD_CRG_FILE" => {
                    return Err(err(line_no, "$ROAD_CRG_FILE includes of other files are not supported"))
                }
                "KD_DEFINITION" => {
                    h.kd_line = Some(line_no);
                    Section::Definition
                }
                other => return Err(err(line_no, format!("unknown block '${other}'"))),
            };
            continue;
        }
        if section == Section::Comment || section == Section::Skipped || line.starts_with('*') {
            continue;
        }
        let content = line.split('!').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        match section {
            Section::RoadCrg => {
                let Some((key, value)) = content.split_once('=') else {
                    return Err(err(
                        line_no,
                        format!("expected KEY = VALUE in $ROAD_CRG, found '{content}'"),
                    ));
                };
                let key = key.trim().to_ascii_lowercase();
                let value_text = value.trim();
                let value = number(value_text).filter(|v| v.is_finite()).ok_or_else(|| {
                    err(
                        line_no,
                        format!("{}: '{value_text}' is not a finite number", key.to_ascii_uppercase()),
                    )
                })?;
                h.keys.push((key, value, line_no));
            }
            Section::Definition => definition_line(&mut h, content, line_no)?,
            Section::None => {
                return Err(err(line_no, format!("'{content}' outside any block")));
            }
            Section::Comment | Section::Skipped => {}
        }
    }
    if h.road_crg_line.is_none() {
        return Err(err(line_no.max(1), "no $ROAD_CRG block in the file"));
    }
    Err(err(line_no.max(1), "no $$$$ line before the data: the file ends in its header"))
}

/// One line of the `$KD_Definition` block.
fn definition_line(h: &mut Header, content: &str, line: usize) -> Result<(), CrgError> {
    if let Some(format) = content.strip_prefix("#:") {
        let format = format.trim().to_ascii_uppercase();
        if !matches!(format.as_str(), "LRFI" | "LDFI" | "KRBI" | "KDBI") {
            return Err(err(line, format!("data format '#:{format}' is not one of LRFI, LDFI, KRBI, KDBI")));
        }
        h.format = Some((line, format));
        return Ok(());
    }
    if content.starts_with("U:") || content.starts_with("u:") {
        return Ok(());
    }
    let Some(definition) = content.strip_prefix("D:").or_else(|| content.strip_prefix("d:")) else {
        return Err(err(line, format!("expected '#:', 'U:' or 'D:' in $KD_Definition, found '{content}'")));
    };
    let mut items = definition.split(',').map(str::trim);
    let name = items.next().unwrap_or("").to_ascii_lowercase();
    let unit = items.next().unwrap_or("");
    let index = h.channels.len();
    let (channel, expected_unit) = if name == "reference line phi" {
        (Channel::Phi, "rad")
    } else if name == "reference line slope" {
        (Channel::Slope, "m/m")
    } else if name == "reference line banking" {
        (Channel::Banking, "m/m")
    } else if let Some(rest) = name.strip_prefix("long section") {
        let rest = rest.trim();
        if let Some(at) = rest.strip_prefix("at") {
            let value = at.trim().strip_prefix('v').map(str::trim).and_then(|t| t.strip_prefix('='));
            let v = value
                .and_then(|t| number(t.trim()))
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(line, format!("long section position '{rest}' is not 'at v = NUMBER'")))?;
            h.by_position.push((v, index));
        } else {
            let n = number(rest)
                .filter(|n| n.is_finite() && *n >= 1.0)
                .ok_or_else(|| err(line, format!("long section number '{rest}' is not a number ≥ 1")))?;
            h.by_number.push((n, index));
        }
        (Channel::Section, "m")
    } else if name.starts_with("reference line") {
        return Err(err(line, format!("channel '{name}' is not supported (only phi, slope, banking)")));
    } else {
        return Err(err(line, format!("unknown data channel '{name}'")));
    };
    if unit != expected_unit {
        return Err(err(line, format!("channel '{name}': unit '{unit}', expected '{expected_unit}'")));
    }
    if channel != Channel::Section && h.channels.iter().any(|(c, _)| *c == channel) {
        return Err(err(line, format!("channel '{name}' defined twice")));
    }
    h.channels.push((channel, line));
    Ok(())
}

/// A number as CRG files write them (Fortran `D` exponents allowed).
fn number(text: &str) -> Option<f64> {
    let t = text.trim();
    if t.is_empty() {
        return None;
    }
    t.replace(['D', 'd'], "E").parse().ok()
}

/// Decoded data records: values per record, with the line each record starts on.
struct Records {
    values: Vec<f64>,
    lines: Vec<usize>,
}

fn build(h: &Header, data_line: usize, data: &[u8]) -> Result<CrgRoad, CrgError> {
    let kd_line = h.kd_line.unwrap_or(data_line);
    let road_line = h.road_crg_line.unwrap_or(data_line);
    let (format_line, format) = h
        .format
        .clone()
        .ok_or_else(|| err(kd_line, "$KD_Definition has no data format line (e.g. '#:LRFI')"))?;
    let _ = format_line;
    let n_channels = h.channels.len();
    if !h.by_position.is_empty() && !h.by_number.is_empty() {
        return Err(err(kd_line, "long sections given both by number and by position"));
    }
    let nv = h.by_position.len() + h.by_number.len();
    if nv < 2 {
        return Err(err(kd_line, format!("at least 2 long sections are needed, found {nv}")));
    }
    let (inc, inc_line) = h
        .key("reference_line_increment")
        .ok_or_else(|| err(road_line, "$ROAD_CRG: missing key REFERENCE_LINE_INCREMENT"))?;
    if inc <= 1e-6 {
        return Err(err(inc_line, format!("REFERENCE_LINE_INCREMENT: {inc} m must be above 1e-6 m")));
    }
    let u_start = h.key("reference_line_start_u").map_or(0.0, |k| k.0);

    // Lateral positions, each long section with its channel index.
    let mut sections: Vec<(f64, usize)> = Vec::with_capacity(nv);
    let right = h.key("long_section_v_right");
    let left = h.key("long_section_v_left");
    let v_inc = h.key("long_section_v_increment");
    if !h.by_position.is_empty() {
        sections.extend(h.by_position.iter().copied());
        sections.sort_by(|a, b| a.0.total_cmp(&b.0));
        if sections.windows(2).any(|w| w[1].0 - w[0].0 <= 1e-9) {
            return Err(err(kd_line, "two long sections at the same v"));
        }
        for (key, found, at) in [
            ("LONG_SECTION_V_RIGHT", right, sections[0].0),
            ("LONG_SECTION_V_LEFT", left, sections[nv - 1].0),
        ] {
            if let Some((value, line)) = found {
                if (value - at).abs() > 1e-3 {
                    return Err(err(
                        line,
                        format!("{key} = {value} m but the long sections end at v = {at} m"),
                    ));
                }
            }
        }
    } else {
        let mut numbered = h.by_number.clone();
        numbered.sort_by(|a, b| a.0.total_cmp(&b.0));
        if numbered.iter().enumerate().any(|(i, (n, _))| (n - (i + 1) as f64).abs() > 1e-9) {
            return Err(err(kd_line, format!("long sections must be numbered 1 to {nv}")));
        }
        let span = (nv - 1) as f64;
        let step = match (v_inc, right, left) {
            (Some((inc_v, line)), r, l) => {
                if inc_v <= 0.0 {
                    return Err(err(line, format!("LONG_SECTION_V_INCREMENT: {inc_v} m must be positive")));
                }
                if let (Some((r, _)), Some((l, _))) = (r, l) {
                    if ((l - r) - inc_v * span).abs() > 1e-6 * (1.0 + (l - r).abs()) {
                        return Err(err(
                            line,
                            format!(
                                "inconsistent increments: LONG_SECTION_V_LEFT - _RIGHT = {} m is not \
                                 {} long sections at {inc_v} m",
                                l - r,
                                nv
                            ),
                        ));
                    }
                }
                inc_v
            }
            (None, Some((r, _)), Some((l, line))) => {
                if l <= r {
                    return Err(err(
                        line,
                        format!("LONG_SECTION_V_LEFT = {l} m is not left of _RIGHT = {r} m"),
                    ));
                }
                (l - r) / span
            }
            _ => {
                return Err(err(
                    road_line,
                    "$ROAD_CRG: numbered long sections need LONG_SECTION_V_INCREMENT or both \
                     LONG_SECTION_V_RIGHT and LONG_SECTION_V_LEFT",
                ))
            }
        };
        let v0 = right.map_or(-step * span / 2.0, |r| r.0);
        sections.extend(numbered.iter().enumerate().map(|(i, (_, idx))| (v0 + i as f64 * step, *idx)));
    }

    let expected = match h.key("reference_line_end_u") {
        Some((end, line)) => {
            let steps = (end - u_start) / inc;
            let rounded = steps.round();
            if rounded < 1.0 || (steps - rounded).abs() > 1e-6 * rounded.max(1.0) {
                return Err(err(
                    line,
                    format!(
                        "inconsistent increments: REFERENCE_LINE_END_U - _START_U = {} m is not a whole \
                         number of REFERENCE_LINE_INCREMENT = {inc} m",
                        end - u_start
                    ),
                ));
            }
            Some(rounded as usize + 1)
        }
        None => None,
    };

    let binary = format.contains('B');
    let double = format.contains('D');
    let records = if binary {
        binary_records(data, n_channels, double, format.starts_with('L'), expected, data_line)?
    } else {
        text_records(data, n_channels, if double { 20 } else { 10 }, data_line)?
    };
    let nu = records.lines.len();
    if let Some(expected) = expected {
        if nu != expected {
            let last = records.lines.last().copied().unwrap_or(data_line);
            return Err(err(
                last,
                format!(
                    "truncated or inconsistent data: {nu} cross sections, but REFERENCE_LINE_START_U, _END_U \
                     and _INCREMENT give {expected}"
                ),
            ));
        }
    }
    if nu < 2 {
        return Err(err(data_line, format!("at least 2 cross sections are needed, found {nu}")));
    }

    let index_of = |c: Channel| h.channels.iter().position(|(k, _)| *k == c);
    let record = |i: usize| &records.values[i * n_channels..(i + 1) * n_channels];
    let mut z = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let r = record(i);
        z.extend(sections.iter().map(|(_, idx)| r[*idx]));
    }
    let v: Vec<f64> = sections.iter().map(|s| s.0).collect();
    let where_is = |i: usize| -> (usize, String) {
        if binary {
            (data_line, format!("binary record {}", i + 1))
        } else {
            (records.lines[i], format!("cross section {}", i + 1))
        }
    };
    let channel_series = |c: Channel, from: usize, name: &str| -> Result<Option<Vec<f64>>, CrgError> {
        let Some(idx) = index_of(c) else { return Ok(None) };
        let mut out = Vec::with_capacity(nu);
        for i in from..nu {
            let value = record(i)[idx];
            if !value.is_finite() {
                let (line, what) = where_is(i);
                return Err(err(line, format!("{what}: reference line {name} is missing (NaN)")));
            }
            out.push(value);
        }
        Ok(Some(out))
    };
    let start_phi = h.key("reference_line_start_phi").map_or(0.0, |k| k.0);
    let heading = channel_series(Channel::Phi, 1, "phi")?.unwrap_or_else(|| vec![start_phi; nu - 1]);
    let slope = channel_series(Channel::Slope, 1, "slope")?;
    let banking = channel_series(Channel::Banking, 0, "banking")?
        .unwrap_or_else(|| vec![h.key("reference_line_start_b").map_or(0.0, |k| k.0); nu]);
    let z0 = h.key("reference_line_start_z").map_or(0.0, |k| k.0);
    let slopes =
        slope.clone().unwrap_or_else(|| vec![h.key("reference_line_start_s").map_or(0.0, |k| k.0); nu - 1]);
    let mut z_reference = Vec::with_capacity(nu);
    z_reference.push(z0);
    for s in &slopes {
        let last = *z_reference.last().unwrap_or(&z0);
        z_reference.push(last + inc * s);
    }
    if let (Some(_), Some((z_end, _))) = (&slope, h.key("reference_line_end_z")) {
        let error = z_end - z_reference[nu - 1];
        for (i, zr) in z_reference.iter_mut().enumerate() {
            *zr += error * i as f64 / (nu - 1) as f64;
        }
    }
    Ok(CrgRoad {
        u_start,
        u_increment: inc,
        v,
        z,
        z_reference,
        banking,
        heading,
        record_lines: records.lines,
        binary,
    })
}

/// Text records: fixed-width fields, each record starting on a new line and wrapped at 80
/// characters.
fn text_records(data: &[u8], n: usize, width: usize, data_line: usize) -> Result<Records, CrgError> {
    let per_line = (80 / width).max(1);
    let mut values = Vec::new();
    let mut lines = Vec::new();
    let mut in_record = 0;
    let mut line_no = data_line;
    for raw in data.split(|b| *b == b'\n') {
        line_no += 1;
        let text: String = raw.iter().map(|b| *b as char).collect();
        let text = text.trim_end_matches(['\r', ' ', '\t']);
        if text.trim().is_empty() {
            continue;
        }
        if in_record == 0 {
            lines.push(line_no);
        }
        let chars: Vec<char> = text.chars().collect();
        let fields = chars.len().div_ceil(width);
        let wanted = (n - in_record).min(per_line);
        if fields > wanted {
            return Err(err(line_no, format!("{fields} values on the line, expected {wanted}")));
        }
        for f in 0..fields {
            let cell: String = chars[f * width..((f + 1) * width).min(chars.len())].iter().collect();
            values.push(text_value(&cell, line_no)?);
        }
        in_record += fields;
        if fields < wanted && in_record < n {
            return Err(err(
                line_no,
                format!(
                    "truncated record: {} of {n} values (a record wraps only after {per_line})",
                    in_record
                ),
            ));
        }
        if in_record == n {
            in_record = 0;
        }
    }
    if in_record != 0 {
        return Err(err(line_no, format!("truncated data: the last record has {in_record} of {n} values")));
    }
    Ok(Records { values, lines })
}

/// One text field: a number, `**unused**` (0), or any other text marking a missing value (NaN).
fn text_value(cell: &str, line: usize) -> Result<f64, CrgError> {
    let t = cell.trim();
    if t == "**unused**" {
        return Ok(0.0);
    }
    if t.is_empty() || !t.chars().all(|c| c.is_ascii_digit() || "+-.eEdD".contains(c)) {
        return Ok(f64::NAN);
    }
    number(t).filter(|v| v.is_finite()).ok_or_else(|| err(line, format!("'{t}' is not a number")))
}

/// Binary records: big-endian floats (4 bytes) or doubles (8), back to back (`K`) or each padded
/// to a multiple of 80 bytes (`L`). Without `REFERENCE_LINE_END_U` trailing all-NaN padding
/// records are dropped.
fn binary_records(
    data: &[u8],
    n: usize,
    double: bool,
    long: bool,
    expected: Option<usize>,
    data_line: usize,
) -> Result<Records, CrgError> {
    let width = if double { 8 } else { 4 };
    let size = n * width;
    let stride = if long { size.div_ceil(80) * 80 } else { size };
    let available = data.len() / stride.max(1);
    let count = match expected {
        Some(e) if available < e => {
            return Err(err(
                data_line,
                format!(
                    "truncated binary data: {} bytes hold {available} records of {stride} bytes, \
                     {e} expected",
                    data.len()
                ),
            ))
        }
        Some(e) => e,
        None => available,
    };
    let mut values = Vec::with_capacity(count * n);
    for r in 0..count {
        let rec = &data[r * stride..r * stride + size];
        values.extend(rec.chunks_exact(width).map(|b| {
            if double {
                f64::from_be_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]])
            } else {
                f64::from(f32::from_be_bytes([b[0], b[1], b[2], b[3]]))
            }
        }));
    }
    let mut count = count;
    if expected.is_none() {
        while count > 0 && values[(count - 1) * n..count * n].iter().all(|v| v.is_nan()) {
            count -= 1;
        }
        values.truncate(count * n);
    }
    Ok(Records { values, lines: vec![data_line; count] })
}

impl CrgRoad {
    /// Number of cross sections.
    pub fn cross_sections(&self) -> usize {
        self.z_reference.len()
    }

    /// m, u of the last cross section.
    pub fn u_end(&self) -> f64 {
        self.u_start + (self.cross_sections() - 1) as f64 * self.u_increment
    }

    /// m, elevation at (u, v), u and v clamped to the grid; NaN where a missing grid value takes
    /// part in the interpolation.
    pub fn elevation(&self, u: f64, v: f64) -> f64 {
        let nu = self.cross_sections();
        let nv = self.v.len();
        let ui = ((u - self.u_start) / self.u_increment).clamp(0.0, (nu - 1) as f64);
        let iu = (ui.floor() as usize).min(nu - 2);
        let tu = ui - iu as f64;
        let vc = v.clamp(self.v[0], self.v[nv - 1]);
        let iv = self.v.partition_point(|x| *x <= vc).clamp(1, nv - 1) - 1;
        let tv = (vc - self.v[iv]) / (self.v[iv + 1] - self.v[iv]);
        let g = |i: usize, j: usize, w: f64| if w == 0.0 { 0.0 } else { w * self.z[i * nv + j] };
        let grid = g(iu, iv, (1.0 - tu) * (1.0 - tv))
            + g(iu + 1, iv, tu * (1.0 - tv))
            + g(iu, iv + 1, (1.0 - tu) * tv)
            + g(iu + 1, iv + 1, tu * tv);
        let zr = self.z_reference[iu] + tu * (self.z_reference[iu + 1] - self.z_reference[iu]);
        let bank = self.banking[iu] + tu * (self.banking[iu + 1] - self.banking[iu]);
        grid + zr + vc * bank
    }

    /// The two track lines of a vehicle of gauge `gauge` (m) whose path runs `offset` (m, to the
    /// left) from the reference line: elevations at v = offset ± gauge/2 at every cross section,
    /// with the path distance s = u - `u_start`. Errors name the line of the cross section where a
    /// track line leaves the grid or meets a missing value.
    pub fn track_lines(&self, gauge: f64, offset: f64) -> Result<Profile, TerrainError> {
        crate::error::require_positive("gauge", gauge)?;
        crate::error::require_finite("track_offset", offset)?;
        let (v_left, v_right) = (offset + gauge / 2.0, offset - gauge / 2.0);
        let (lo, hi) = (self.v[0], self.v[self.v.len() - 1]);
        let first = self.record_lines.first().copied().unwrap_or(1);
        if v_right < lo - 1e-12 || v_left > hi + 1e-12 {
            return Err(TerrainError::Csv {
                line: first,
                reason: format!(
                    "the track lines at v = {v_right} m and {v_left} m leave the road's long sections \
                     ({lo} m to {hi} m)"
                ),
            });
        }
        let mut left = Vec::with_capacity(self.cross_sections());
        let mut right = Vec::with_capacity(self.cross_sections());
        for i in 0..self.cross_sections() {
            let u = self.u_start + i as f64 * self.u_increment;
            for (side, v, out) in [("left", v_left, &mut left), ("right", v_right, &mut right)] {
                let z = self.elevation(u, v);
                if !z.is_finite() {
                    let (line, what) = if self.binary {
                        (first, format!("binary record {}", i + 1))
                    } else {
                        (self.record_lines[i], format!("cross section {}", i + 1))
                    };
                    return Err(TerrainError::Csv {
                        line,
                        reason: format!(
                            "{what} (u = {u} m): missing value (NaN) under the {side} track at v = {v} m"
                        ),
                    });
                }
                out.push(z);
            }
        }
        Ok(Profile {
            gauge,
            left: TrackProfile::new(0.0, self.u_increment, left),
            right: TrackProfile::new(0.0, self.u_increment, right),
        })
    }

    /// Path curvature of the reference line as (s, κ) points, s = u - `u_start`, κ in 1/m (> 0
    /// turning left), linear between the points: the heading change over each inner cross section
    /// (wrapped to ±π) divided by the increment there, and zero at both ends of the road. Its
    /// integral is the polyline's heading taken as linear between segment midpoints (the heading
    /// of the first segment at the start, of the last at the end). Empty for a straight line.
    pub fn curvature_points(&self) -> Vec<(f64, f64)> {
        let inner: Vec<(f64, f64)> = self
            .heading
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let turn = (w[1] - w[0] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                ((i + 1) as f64 * self.u_increment, turn / self.u_increment)
            })
            .collect();
        if inner.iter().all(|p| p.1 == 0.0) {
            return Vec::new();
        }
        let end = (self.cross_sections() - 1) as f64 * self.u_increment;
        std::iter::once((0.0, 0.0)).chain(inner).chain(std::iter::once((end, 0.0))).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = concat!(
        "$CT\n",
        "small road\n",
        "$\n",
        "$ROAD_CRG\n",
        "REFERENCE_LINE_START_U = 2.0\n",
        "REFERENCE_LINE_END_U = 4.0\n",
        "REFERENCE_LINE_INCREMENT = 1.0 ! m\n",
        "LONG_SECTION_V_RIGHT = -1.0\n",
        "LONG_SECTION_V_LEFT = 1.0\n",
        "LONG_SECTION_V_INCREMENT = 1.0\n",
        "$\n",
        "$KD_Definition\n",
        "#:LRFI\n",
        "D:reference line phi,rad\n",
        "D:long section 1,m\n",
        "D:long section 2,m\n",
        "D:long section 3,m\n",
        "$\n",
        "$$$$$$$$$$\n",
        "**unused** 0.0000000 1.0000000 2.0000000\n",
        " 0.1000000 0.0000000 1.0000000 2.0000000\n",
        " 0.3000000 1.0000000 2.0000000 3.0000000\n",
    );

    fn message(text: &str) -> String {
        parse(text.as_bytes()).unwrap_err().to_string()
    }

    #[test]
    fn a_small_file_reads_as_written() {
        let road = parse(SMALL.as_bytes()).unwrap();
        assert_eq!(road.v, vec![-1.0, 0.0, 1.0]);
        assert_eq!(road.cross_sections(), 3);
        assert_eq!(road.heading, vec![0.1, 0.3]);
        assert_eq!(road.elevation(2.0, -1.0), 0.0);
        // Halfway between the last two cross sections, a quarter from the centre to the left.
        assert!((road.elevation(3.5, 0.25) - (0.5 * 1.25 + 0.5 * 2.25)).abs() < 1e-12);
        let p = road.track_lines(1.0, 0.0).unwrap();
        assert_eq!(p.left.samples(), &[1.5, 1.5, 2.5]);
        assert_eq!(p.right.samples(), &[0.5, 0.5, 1.5]);
        // Zero at both ends, the turn of 0.2 rad over the 1 m increment at the inner cross section.
        let k = road.curvature_points();
        assert_eq!(k.len(), 3);
        assert_eq!((k[0], k[2]), ((0.0, 0.0), (2.0, 0.0)));
        assert!((k[1].1 - 0.2).abs() < 1e-12 && k[1].0 == 1.0);
    }

    #[test]
    fn bad_files_name_their_line() {
        assert!(message("$CT\nx\n$\n$KD_Definition\n#:LRFI\n$\n$$$$\n").starts_with("line 7: no $ROAD_CRG"));
        let truncated = SMALL.rsplit_once(" 0.3000000").unwrap().0;
        assert!(message(truncated).contains("truncated or inconsistent data"), "{}", message(truncated));
        let half = format!("{} 0.3000000 1.0000000\n", truncated);
        assert!(message(&half).starts_with("line 22: truncated"), "{}", message(&half));
        let inconsistent = SMALL.replace("LONG_SECTION_V_INCREMENT = 1.0", "LONG_SECTION_V_INCREMENT = 0.7");
        assert!(
            message(&inconsistent).starts_with("line 10: inconsistent increments"),
            "{}",
            message(&inconsistent)
        );
        let uneven = SMALL.replace("END_U = 4.0", "END_U = 4.5");
        assert!(message(&uneven).starts_with("line 6: inconsistent increments"));
        let bad_value = SMALL.replace("START_U = 2.0", "START_U = two");
        assert!(message(&bad_value).starts_with("line 5: REFERENCE_LINE_START_U: 'two'"));
    }

    #[test]
    fn missing_values_under_a_track_are_refused_with_their_line() {
        let holed = SMALL.replace(" 0.1000000 0.0000000", " 0.1000000**********");
        let road = parse(holed.as_bytes()).unwrap();
        // The right track line runs over the hole; a narrow vehicle on the left does not.
        let e = road.track_lines(1.0, 0.0).unwrap_err().to_string();
        assert!(
            e.starts_with("line 21: cross section 2 (u = 3 m): missing value (NaN) under the right track"),
            "{e}"
        );
        assert!(road.track_lines(1.0, 0.5).is_ok());
        let e = road.track_lines(3.0, 0.0).unwrap_err().to_string();
        assert!(e.contains("leave the road"), "{e}");
    }

    #[test]
    fn binary_data_reads_like_text() {
        let header = SMALL.split("$$$$$$$$$$\n").next().unwrap().replace("#:LRFI", "#:KRBI");
        let mut bytes = format!("{header}$$$$$$$$$$\n").into_bytes();
        for value in [0.0f32, 0.0, 1.0, 2.0, 0.1, 0.0, 1.0, 2.0, 0.3, 1.0, 2.0, 3.0] {
            bytes.extend(value.to_be_bytes());
        }
        let binary = parse(&bytes).unwrap();
        let text = parse(SMALL.as_bytes()).unwrap();
        assert_eq!(binary.z, text.z);
        assert_eq!(binary.heading, vec![f64::from(0.1f32), f64::from(0.3f32)]);
        let e = parse(&bytes[..bytes.len() - 1]).unwrap_err().to_string();
        assert!(e.starts_with("line 19: truncated binary data"), "{e}");
    }
}
