//! Vehicle files: a whole [`VehicleParams`] as TOML, the format of the built-in presets
//! (`presets/*.toml`) and of `[vehicle] file = "..."` in a scenario. Pure: the caller reads the
//! file and hands over its text and a name for the messages.
//!
//! The keys are the fields of [`VehicleParams`] and its parts, read off their serde impls (see
//! [`schema`]), so a field added to the structure is a key of the file with no change here.
//! Every key is required; the only ones that may be left out are the `Option`s of the structure
//! (`gun`, `engine`, `top_run`, a station's `damper` and `preload`, the tensioner's
//! `right_preload`): leaving the table (or key) out means "none". There are no defaults.
//!
//! Every error is one line naming the file, the line and the key, checked in this order:
//! TOML syntax; unknown keys, then missing keys (the first in the file); wrong types (serde);
//! values ([`VehicleParams::validate`], its field path mapped back to the line of the key).

pub mod schema;

use std::collections::HashMap;

use crate::error::VehicleError;
use crate::VehicleParams;
use schema::{join, Schema};

/// Parses and checks a vehicle file. `name` (the file as given, or `preset 'mbt'`) starts every
/// message; the error is [`VehicleError::InvalidFile`].
pub fn from_toml(name: &str, text: &str) -> Result<VehicleParams, VehicleError> {
    let table: toml::Table = text.parse().map_err(|e| toml_error(name, text, &e))?;
    let lines = KeyLines::scan(text);
    if let Some(schema) = Schema::of::<VehicleParams>() {
        let mut issues = Vec::new();
        check_keys(&schema, &table, "", "", &lines, &mut issues);
        // Unknown keys before missing ones (a misspelt key also leaves its right name missing),
        // each the first in the file; one without a line (a missing top-level key) last.
        let first =
            issues.into_iter().min_by_key(|(missing, line, _)| (*missing, line.unwrap_or(usize::MAX)));
        if let Some((_, line, message)) = first {
            return Err(file_error(name, line, message));
        }
    }
    let params: VehicleParams = toml::from_str(text).map_err(|e| toml_error(name, text, &e))?;
    params.validate().map_err(|e| match e {
        VehicleError::InvalidParameter { field, reason } => {
            file_error(name, lines.line_of(&field), format!("{field}: {reason}"))
        }
        other => file_error(name, None, other.to_string()),
    })?;
    Ok(params)
}

/// The vehicle as a vehicle file, with the unit of every key in a comment. [`from_toml`] of the
/// result gives `params` back bit for bit (floats are written in Rust's shortest round-trip form).
pub fn to_toml(params: &VehicleParams) -> String {
    let body = toml::to_string(params).expect("a VehicleParams always serialises to TOML");
    let lines = KeyLines::scan(&body);
    let unit_of_line: HashMap<usize, &str> = lines
        .entries
        .iter()
        .filter(|e| !e.header)
        .filter_map(|e| unit(&index_free(&e.path)).map(|u| (e.line, u)))
        .collect();
    let mut out = String::from(
        "# trackride vehicle file (docs/vehicle-presets.md). Every key is required; the optional\n\
         # parts (gun, engine, a free top run, a station's damper and preload, the right track's\n\
         # own tensioner preload) are left out when there are none.\n\
         # SI units; hull frame: x forward, y left, z up.\n",
    );
    for (i, line) in body.lines().enumerate() {
        out.push_str(line);
        if let Some(u) = unit_of_line.get(&(i + 1)) {
            out.push_str("  # ");
            out.push_str(u);
        }
        out.push('\n');
    }
    out
}

/// The line of the key or table header `path` (`duration`, `motion.speed_kmh`) in a TOML text,
/// else of its nearest enclosing table, for messages about a value read from it; shared with
/// scenario files.
pub fn key_line(text: &str, path: &str) -> Option<usize> {
    KeyLines::scan(text).line_of(path)
}

fn file_error(name: &str, line: Option<usize>, message: String) -> VehicleError {
    let message = match line {
        Some(l) => format!("{name}:{l}: {message}"),
        None => format!("{name}: {message}"),
    };
    VehicleError::InvalidFile { line, message }
}

fn toml_error(name: &str, text: &str, err: &toml::de::Error) -> VehicleError {
    let line = err.span().map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
    VehicleError::InvalidFile { line, message: describe_toml_error(name, text, err) }
}

/// Unknown keys (not a field of the table's struct) and missing ones (a field that is not an
/// `Option`) of `table` at `path` (`stations[2]`; schema path `stations[]`) and below.
fn check_keys(
    schema: &Schema,
    table: &toml::Table,
    schema_path: &str,
    path: &str,
    lines: &KeyLines,
    issues: &mut Vec<(bool, Option<usize>, String)>,
) {
    let Some(fields) = schema.tables.get(schema_path) else { return };
    for (key, value) in table {
        let key_path = join(path, key);
        if !fields.contains(&key.as_str()) {
            let expected: Vec<String> = fields.iter().map(|f| format!("'{f}'")).collect();
            issues.push((
                false,
                lines.line_of(&key_path),
                format!("unknown key '{key_path}', expected one of {}", expected.join(", ")),
            ));
            continue;
        }
        let child = join(schema_path, key);
        match value {
            toml::Value::Table(t) => check_keys(schema, t, &child, &key_path, lines, issues),
            toml::Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    if let toml::Value::Table(t) = item {
                        let (sp, p) = (format!("{child}[]"), format!("{key_path}[{i}]"));
                        check_keys(schema, t, &sp, &p, lines, issues);
                    }
                }
            }
            _ => {}
        }
    }
    for field in fields {
        if !table.contains_key(*field) && !schema.optional.contains(&join(schema_path, field)) {
            let line = if path.is_empty() { None } else { lines.line_of(path) };
            issues.push((true, line, format!("missing key '{}'", join(path, field))));
        }
    }
}

/// `stations[2].damper.bump` → `stations[].damper.bump`.
fn index_free(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push_str("[]");
            }
            ']' => in_index = false,
            _ if !in_index => out.push(c),
            _ => {}
        }
    }
    out
}

/// The unit comment of a key (schema path), for [`to_toml`].
fn unit(path: &str) -> Option<&'static str> {
    let leaf = path.rsplit('.').next().unwrap_or(path);
    let table = path.rsplit_once('.').map_or("", |(t, _)| t);
    Some(match (table, leaf) {
        ("hull", "mass") => "kg, the chassis (the running gear and tracks come on top)",
        ("hull", "inertia") => "kg·m², about the centre of mass in hull axes",
        ("hull", "com") => "m, centre of mass",
        ("", "driver_seat") => "m, driver's seat reference point",
        ("", "right_side_x_offset") => "m, x shift of the right track's stations",
        ("track", "gauge") => "m",
        ("track", "pad_stiffness") => "N/m, per wheel",
        ("track", "pad_damping") => "N·s/m, per wheel",
        ("track", "traction_coefficient") => "1",
        ("track", "side_slip_damping") => "N·s/m, whole vehicle",
        ("track", "shoe_pitch" | "shoe_thickness" | "shoe_joint_gap") => "m",
        ("track", "shoe_mass") => "kg, one shoe",
        ("track", "shoe_count") => "shoes in one loop",
        ("track", "longitudinal_stiffness") => "N/m, one whole loop",
        ("tensioner", "stiffness") => "N/m",
        ("tensioner", "damping") => "N·s/m",
        ("tensioner", "preload") => "N, at rest on level ground",
        ("tensioner", "right_preload") => "N, the right track's at rest",
        ("tensioner", "axis") => "hull x, z: the way it pushes the idler",
        ("sprocket", "end") => "front or rear",
        ("sprocket", "teeth") => "one per shoe pitch",
        ("stations[]", "pivot_x" | "pivot_z" | "arm_length" | "wheel_radius") => "m",
        ("stations[]", "static_arm_angle") => "rad, below the hull x axis",
        ("stations[]", "torsion_stiffness") => "N·m/rad",
        ("stations[]", "torsion_damping") => "N·m·s/rad",
        ("stations[]", "preload") => "N·m",
        ("stations[]", "wheel_mass" | "arm_mass") => "kg",
        ("stations[].damper", "bump" | "rebound") => "N·s/m at the wheel",
        ("stations[].damper", "blow_off_velocity") => "m/s",
        ("stations[].damper", "blow_off_ratio") => "1",
        ("stations[].bump_stop" | "stations[].rebound_stop", "clearance") => "m of wheel travel",
        ("stations[].bump_stop" | "stations[].rebound_stop", "stiffness") => "N/m",
        ("stations[].bump_stop" | "stations[].rebound_stop", "progressive") => "N/m²",
        ("front_wheel" | "rear_wheel", "x" | "z" | "radius") => "m",
        ("front_wheel" | "rear_wheel", "mass") => "kg",
        ("gun", "turret_axis" | "trunnion_offset" | "recoil_stroke") => "m",
        ("gun", "projectile_mass" | "charge_mass" | "recoil_mass") => "kg",
        ("gun", "muzzle_velocity") => "m/s",
        ("gun", "gas_velocity_factor") => "1, of the muzzle velocity",
        ("engine", "mount") => "m",
        ("engine", "rpm") => "1/min",
        ("engine", "force_amplitude") => "N",
        ("engine", "moment_amplitude") => "N·m",
        ("top_run", "damping_ratio") => "1, of every string mode",
        _ => return None,
    })
}

/// Where each key and table header of a TOML text is: its full path (`stations[2].damper.bump`,
/// indices from 0 as in [`VehicleParams::validate`]'s field names) and line. A line scanner for
/// the usual layout (headers, `key = value`, dotted keys; inline tables and multi-line arrays
/// count as the line of their key), enough to point messages at the right line.
struct KeyLines {
    entries: Vec<KeyLine>,
}

struct KeyLine {
    path: String,
    line: usize,
    header: bool,
}

impl KeyLines {
    fn scan(text: &str) -> Self {
        let mut entries = Vec::new();
        let mut arrays: HashMap<String, usize> = HashMap::new();
        let mut current = String::new();
        let mut depth = 0i32;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let l = strip_comment(raw).trim();
            if depth > 0 {
                depth += bracket_balance(l);
                continue;
            }
            if let Some(inner) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")).filter(|k| is_key(k))
            {
                let segments = key_segments(inner);
                let (last, parents) = segments.split_last().expect("a key has a segment");
                let base = join(&resolve(&arrays, parents), last);
                let n = arrays.entry(base.clone()).or_insert(0);
                *n += 1;
                current = format!("{base}[{}]", *n - 1);
                entries.push(KeyLine { path: current.clone(), line, header: true });
            } else if let Some(inner) =
                l.strip_prefix('[').and_then(|r| r.strip_suffix(']')).filter(|k| is_key(k))
            {
                current = resolve(&arrays, &key_segments(inner));
                entries.push(KeyLine { path: current.clone(), line, header: true });
            } else if let Some((key, value)) = l.split_once('=').filter(|(k, _)| is_key(k)) {
                let path = join(&current, &key_segments(key).join("."));
                entries.push(KeyLine { path, line, header: false });
                depth = bracket_balance(value).max(0);
            }
        }
        Self { entries }
    }

    /// The line of `path`, else of the nearest enclosing key or table, else of the first key
    /// inside it.
    fn line_of(&self, path: &str) -> Option<usize> {
        let within = |inner: &str, outer: &str| {
            inner.strip_prefix(outer).is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
        };
        if let Some(e) = self.entries.iter().find(|e| e.path == path) {
            return Some(e.line);
        }
        let enclosing = self.entries.iter().filter(|e| within(path, &e.path)).max_by_key(|e| e.path.len());
        if let Some(e) = enclosing {
            return Some(e.line);
        }
        self.entries.iter().filter(|e| within(&e.path, path)).map(|e| e.line).min()
    }
}

/// The path of a header's segments, with the last element of every array of tables on the way.
fn resolve(arrays: &HashMap<String, usize>, segments: &[String]) -> String {
    let mut path = String::new();
    for seg in segments {
        path = join(&path, seg);
        if let Some(n) = arrays.get(&path) {
            path = format!("{path}[{}]", n - 1);
        }
    }
    path
}

fn is_key(k: &str) -> bool {
    let k = k.trim();
    !k.is_empty() && k.chars().all(|c| c.is_alphanumeric() || "_-. \"'".contains(c))
}

fn key_segments(k: &str) -> Vec<String> {
    k.split('.').map(|s| s.trim().trim_matches(|c| c == '"' || c == '\'').to_string()).collect()
}

/// The line without its comment (a `#` outside a string).
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (Some('"'), '\\') if !escaped => {
                escaped = true;
                continue;
            }
            (Some(q), _) if c == q && !escaped => quote = None,
            (None, '"' | '\'') => quote = Some(c),
            (None, '#') => return &line[..i],
            _ => {}
        }
        escaped = false;
    }
    line
}

/// Opening minus closing brackets outside strings (a multi-line array is open while > 0).
fn bracket_balance(value: &str) -> i32 {
    let mut quote: Option<char> = None;
    let mut balance = 0;
    for c in strip_comment(value).chars() {
        match (quote, c) {
            (Some(q), _) if c == q => quote = None,
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => balance += 1,
            (None, ']' | '}') => balance -= 1,
            _ => {}
        }
    }
    balance
}

/// Turns a TOML/serde error into one line: `FILE:LINE: [table] message`, with serde's backticks
/// made into quotes and "field" called "key" as the docs do. Shared by scenario files, vehicle
/// files and the other TOML inputs of the CLI.
pub fn describe_toml_error(name: &str, text: &str, err: &toml::de::Error) -> String {
    let message =
        err.message().trim().replace("unknown field", "unknown key").replace("missing field", "missing key");
    let message = message.replace('`', "'").replace('\n', " ");
    let Some(span) = err.span() else {
        return format!("{name}: {message}");
    };
    // A key missing from a table comes with the table's span: a `[table]`'s starts at its header,
    // the top level's at the file's start (its own keys, none if it has none). A key missing from
    // the top level is on no line, and the table that opens the file is not the one missing it.
    let top_level = span.start == 0 && (span.is_empty() || !text.starts_with('['));
    if top_level && message.starts_with("missing key") {
        return format!("{name}: {message}");
    }
    let start = span.start.min(text.len());
    let line = text[..start].matches('\n').count() + 1;
    let table = enclosing_table(text, start);
    let line_text = text.lines().nth(line - 1).unwrap_or("");
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    // A row of a multi-line array (or a line of a multi-line string) belongs to the key that
    // opened the value, lines above.
    let key = match Headers::scan(&text[..line_start]).open_key {
        Some(open) => Some(open),
        None => line_text
            .split_once('=')
            .map(|(k, _)| k.trim().to_string())
            .filter(|k| !k.is_empty() && !k.starts_with('[')),
    };
    let key_part = match key {
        Some(k) if !message.contains(&format!("'{k}'")) => format!(" {k}:"),
        _ => String::new(),
    };
    format!("{name}:{line}: {table}{key_part} {message}")
}

/// The table an error at byte `start` of `text` is in: `[table]`, `[[array]] #n` or "top level".
fn enclosing_table(text: &str, start: usize) -> String {
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let before_line = Headers::scan(&text[..line_start]);
    let partial = &text[line_start..start];
    let line = text[line_start..].lines().next().unwrap_or("");
    let on_header = !before_line.in_value && is_header(line);
    if let Some(inner) = partial.trim_start().strip_prefix('[').filter(|_| on_header) {
        // The error is on a key of a header (`[comfrot]`, `[vehicle.extra]`): that key belongs to
        // the table the header's leading segments name, not to the table before the header.
        let inner = inner.strip_prefix('[').unwrap_or(inner).trim_end();
        let parent = header_name(inner.strip_suffix('.').unwrap_or(""));
        if parent.is_empty() {
            return "top level".to_string();
        }
        return match before_line.counts.get(&parent) {
            Some(n) => format!("[[{parent}]] #{n}"),
            None => format!("[{parent}]"),
        };
    }
    // A span that starts at a header covers that whole table (a key missing from it): the
    // header is the one in force.
    let through = if partial.trim().is_empty() && on_header { line_start + line.len() } else { start };
    Headers::scan(&text[..through]).current.unwrap_or_else(|| "top level".to_string())
}

/// The table headers of a TOML text up to some point.
struct Headers {
    /// The `[table]` or `[[array]] #n` in force at the end (none at the top level).
    current: Option<String>,
    /// How many times each array of tables has been opened.
    counts: HashMap<String, usize>,
    /// The end is inside a multi-line value (where a `[1, 2]` row is no header).
    in_value: bool,
    /// The key whose multi-line value the end is inside, as written.
    open_key: Option<String>,
}

impl Headers {
    fn scan(before: &str) -> Self {
        let mut current: Option<String> = None;
        let mut counts: HashMap<String, usize> = HashMap::new();
        let mut depth = 0i32;
        let mut open_key = None;
        for line in before.lines() {
            let l = strip_comment(line).trim();
            if depth > 0 {
                depth += bracket_balance(l);
                continue;
            }
            if !is_header(l) {
                if let Some((key, value)) = l.split_once('=') {
                    depth = bracket_balance(value).max(0);
                    open_key = Some(key.trim().to_string());
                }
            } else if let Some(inner) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
                let name = header_name(inner);
                let n = counts.entry(name.clone()).or_insert(0);
                *n += 1;
                current = Some(format!("[[{name}]] #{n}"));
            } else if let Some(inner) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
                current = Some(format!("[{}]", header_name(inner)));
            }
        }
        Self { current, counts, in_value: depth > 0, open_key: open_key.filter(|_| depth > 0) }
    }
}

/// Whether `line` is a `[table]` or `[[array]]` header (not a row of a multi-line array).
fn is_header(line: &str) -> bool {
    let l = strip_comment(line).trim();
    let inner = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]"));
    inner.or_else(|| l.strip_prefix('[').and_then(|r| r.strip_suffix(']'))).is_some_and(is_key)
}

/// A header's dotted key as written in messages: `[ "terrain" . obstacles ]` is `terrain.obstacles`.
fn header_name(inner: &str) -> String {
    if inner.trim().is_empty() {
        return String::new();
    }
    key_segments(inner).join(".")
}

#[cfg(test)]
pub(crate) mod tests;
