use super::*;
use crate::presets;

/// Panics naming the first field where `a` and `b` differ, comparing every float by its bits
/// (so −0.0 ≠ 0.0 and a NaN equals the same NaN).
#[track_caller]
pub(crate) fn assert_same_bits(a: &VehicleParams, b: &VehicleParams) {
    fn walk(path: &str, a: &toml::Value, b: &toml::Value) {
        use toml::Value::*;
        match (a, b) {
            (Float(x), Float(y)) => {
                assert_eq!(x.to_bits(), y.to_bits(), "{path}: {x:?} vs {y:?}");
            }
            (Table(x), Table(y)) => {
                let kx: Vec<&std::string::String> = x.keys().collect();
                let ky: Vec<&std::string::String> = y.keys().collect();
                assert_eq!(kx, ky, "{path}: keys differ");
                for (k, v) in x {
                    walk(&join(path, k), v, y.get(k).unwrap());
                }
            }
            (Array(x), Array(y)) => {
                assert_eq!(x.len(), y.len(), "{path}: lengths differ");
                for (i, (u, v)) in x.iter().zip(y).enumerate() {
                    walk(&format!("{path}[{i}]"), u, v);
                }
            }
            _ => assert_eq!(a, b, "{path}"),
        }
    }
    let a = toml::Value::try_from(a).unwrap();
    let b = toml::Value::try_from(b).unwrap();
    walk("", &a, &b);
}

fn load(text: &str) -> Result<VehicleParams, String> {
    from_toml("v.toml", text).map_err(|e| e.to_string())
}

/// The 1-based line of the `n`th (from 0) line containing `needle`.
fn line_with(text: &str, needle: &str, n: usize) -> usize {
    text.lines().enumerate().filter(|(_, l)| l.contains(needle)).nth(n).expect("needle in text").0 + 1
}

/// The text with line `line` (1-based) replaced by `with` (several lines allowed, or none).
fn replace_line(text: &str, line: usize, with: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out: Vec<&str> = lines[..line - 1].to_vec();
    out.extend(with.lines());
    out.extend(&lines[line..]);
    out.join("\n") + "\n"
}

/// A vehicle with every optional part present: gun, engine, dampers, preloads and the right
/// track's own tensioner preload.
fn everything() -> VehicleParams {
    let mut v = presets::mbt();
    v.tensioner.right_preload = Some(5.5e4);
    for (i, s) in v.stations.iter_mut().enumerate() {
        s.preload = Some(1.0e4 + i as f64);
        if s.damper.is_none() {
            s.damper = Some(crate::DamperParams {
                bump: 1.0,
                rebound: 2.0,
                blow_off_velocity: 0.3,
                blow_off_ratio: 0.5,
            });
        }
    }
    v
}

#[test]
fn a_file_with_every_parameter_loads_and_round_trips() {
    let v = everything();
    let text = to_toml(&v);
    assert!(text.contains("preload = ") && text.contains("[gun]") && text.contains("[engine]"), "{text}");
    assert!(text.contains("right_preload = 55000.0  # N, the right track's at rest"), "{text}");
    let back = from_toml("v.toml", &text).unwrap();
    assert_same_bits(&back, &v);
    assert_eq!(back, v);
}

#[test]
fn to_toml_round_trips_both_presets_bit_for_bit_with_units_in_comments() {
    for name in presets::NAMES {
        let v = presets::by_name(name).unwrap();
        let text = to_toml(&v);
        assert!(text.contains("mass = ") && text.contains("# kg"), "{text}");
        assert_same_bits(&from_toml("v.toml", &text).unwrap(), &v);
    }
}

#[test]
fn absent_options_are_left_out_and_read_as_none() {
    let m113 = presets::m113();
    assert!(m113.gun.is_none() && m113.stations[2].damper.is_none());
    let text = to_toml(&m113);
    assert!(!text.contains("[gun]"), "{text}");
    let back = load(&text).unwrap();
    assert!(back.gun.is_none() && back.stations[2].damper.is_none() && back.stations[0].damper.is_some());
    // the mbt's stations derive their preloads: its one `preload` is the tensioner's
    let mbt = presets::mbt();
    assert!(mbt.stations.iter().all(|s| s.preload.is_none()));
    let text = to_toml(&mbt);
    assert_eq!(text.matches("preload = ").count(), 1, "{text}");
    assert!(load(&text).unwrap().stations.iter().all(|s| s.preload.is_none()));
}

#[test]
fn an_unknown_key_names_file_line_and_key() {
    let text = to_toml(&presets::mbt());
    let header = line_with(&text, "[[stations]]", 2);
    let bad = replace_line(&text, header, "[[stations]]\ndampr = 3");
    let err = load(&bad).unwrap_err();
    assert!(
        err.starts_with(&format!("v.toml:{}: unknown key 'stations[2].dampr', expected one of", header + 1)),
        "{err}"
    );
    assert!(err.contains("'damper'") && !err.contains('\n'), "lists the keys, one line: {err}");
    // An unknown table, and an unknown key inside an optional table.
    let bad = format!("{text}[turret]\nmass = 1\n");
    assert!(load(&bad).unwrap_err().contains("unknown key 'turret'"));
    let at = line_with(&text, "rpm = ", 0);
    let bad = replace_line(&text, at, "rpms = 2000");
    assert_eq!(
        load(&bad).unwrap_err().split(", expected").next().unwrap(),
        format!("v.toml:{at}: unknown key 'engine.rpms'")
    );
}

#[test]
fn a_missing_key_names_file_line_and_key() {
    let text = to_toml(&presets::mbt());
    let at = line_with(&text, "torsion_stiffness = ", 1);
    let err = load(&replace_line(&text, at, "")).unwrap_err();
    let header = line_with(&text, "[[stations]]", 1);
    assert_eq!(err, format!("v.toml:{header}: missing key 'stations[1].torsion_stiffness'"));
    let at = line_with(&text, "mass = ", 0);
    assert!(text.lines().nth(at - 1).unwrap().starts_with("mass = "), "hull.mass comes first");
    let err = load(&replace_line(&text, at, "")).unwrap_err();
    assert_eq!(err, format!("v.toml:{}: missing key 'hull.mass'", line_with(&text, "[hull]", 0)));
    let at = line_with(&text, "name = ", 0);
    assert_eq!(load(&replace_line(&text, at, "")).unwrap_err(), "v.toml: missing key 'name'");
    // A whole required table.
    let err = load(&text.replace("[front_wheel]", "[front_wheels]")).unwrap_err();
    assert!(err.contains("unknown key 'front_wheels'"), "the first problem in the file: {err}");
}

#[test]
fn a_bad_value_names_file_line_and_key() {
    let text = to_toml(&presets::mbt());
    let at = line_with(&text, "torsion_stiffness = ", 3);
    let err = load(&replace_line(&text, at, "torsion_stiffness = -1.0")).unwrap_err();
    assert_eq!(
        err,
        format!("v.toml:{at}: stations[3].torsion_stiffness: must be positive and finite, got -1")
    );
    // A value inside an inline table counts as the line of the table's key.
    let header = line_with(&text, "[[stations]]", 0);
    let table = line_with(&text, "[stations.bump_stop]", 0);
    let inline = "bump_stop = { clearance = -0.1, stiffness = 1.0, progressive = 0.0 }";
    // the first station's bump-stop table (header and three keys) as an inline table
    let mut lines: Vec<&str> = text
        .lines()
        .enumerate()
        .filter(|(i, _)| !(table - 1..table + 3).contains(i))
        .map(|(_, l)| l)
        .collect();
    lines.insert(header, inline);
    let bad = lines.join("\n") + "\n";
    let err = load(&bad).unwrap_err();
    assert_eq!(
        err,
        format!(
            "v.toml:{}: stations[0].bump_stop.clearance: must be positive and finite, got -0.1",
            header + 1
        )
    );
}

#[test]
fn a_wrong_type_or_bad_syntax_names_file_line_and_key() {
    let text = to_toml(&presets::mbt());
    let at = line_with(&text, "gauge = ", 0);
    let err = load(&replace_line(&text, at, "gauge = \"wide\"")).unwrap_err();
    assert!(err.starts_with(&format!("v.toml:{at}: [track] gauge:")), "{err}");
    let err = load(&replace_line(&text, at, "gauge = = 3")).unwrap_err();
    assert!(err.starts_with(&format!("v.toml:{at}:")), "{err}");
    assert!(!err.contains('\n'), "{err}");
}

#[test]
fn key_lines_follow_arrays_of_tables_dotted_headers_and_multi_line_arrays() {
    let text = "name = 'x' # a\n[[s]]\na = 1\n[[s]]\nb = [\n  [1],\n  [2]\n]\n[s.d]\nc = 2\n[t]\nu.v = 3\n";
    let lines = KeyLines::scan(text);
    let paths: Vec<(&str, usize)> = lines.entries.iter().map(|e| (e.path.as_str(), e.line)).collect();
    assert_eq!(
        paths,
        [
            ("name", 1),
            ("s[0]", 2),
            ("s[0].a", 3),
            ("s[1]", 4),
            ("s[1].b", 5),
            ("s[1].d", 9),
            ("s[1].d.c", 10),
            ("t", 11),
            ("t.u.v", 12)
        ]
    );
    assert_eq!(lines.line_of("s[1].b[1]"), Some(5));
    assert_eq!(lines.line_of("t"), Some(11));
    assert_eq!(lines.line_of("nothing"), None);
}

#[test]
fn a_bad_value_inside_a_multi_line_array_names_its_key_and_line() {
    let text = "d = 2\n[motion]\nspeed_points = [\n  [0, 10],\n  [1, \"x\"],\n]\nmax = [\n  1,\n]\n";
    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Motion {
        speed_points: Vec<[f64; 2]>,
    }
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct File {
        d: f64,
        motion: Motion,
    }
    let err = toml::from_str::<File>(text).unwrap_err();
    let message = describe_toml_error("s.toml", text, &err);
    assert!(message.starts_with("s.toml:5: [motion] speed_points: invalid type"), "{message}");
    // after the array has closed, a key is its own line's again
    let text = "d = 2\n[motion]\nspeed_points = [\n  [0, 10],\n]\nextra = 3\n";
    let err = toml::from_str::<File>(text).unwrap_err();
    let message = describe_toml_error("s.toml", text, &err);
    assert!(message.starts_with("s.toml:6: [motion] unknown key 'extra'"), "{message}");
}
