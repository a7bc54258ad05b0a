//! The ASAM OpenCRG sample roads (tests/data/crg, Apache-2.0, see its README) load, and mutated
//! CRG text never makes the reader panic.

use proptest::prelude::*;
use terrain::crg;

fn sample(name: &str) -> Vec<u8> {
    let path = format!("{}/tests/data/crg/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn every_sample_loads_with_the_size_its_header_states() {
    // (file, cross sections, long sections, u start, v right, v left) as each header states them.
    let cases = [
        ("handmade_straight.crg", 23, 7, 0.0, -1.5, 1.5),
        ("handmade_straight_minimalist.crg", 23, 7, 0.0, -1.5, 1.5),
        ("handmade_curved.crg", 23, 7, 0.0, -1.5, 1.5),
        ("handmade_arc.crg", 23, 7, 0.0, -1.5, 1.5),
        ("handmade_sloped.crg", 23, 7, 0.0, -1.5, 1.5),
        ("handmade_banked.crg", 23, 7, 0.0, -1.5, 1.5),
        ("handmade_curved_banked_sloped.crg", 23, 7, 0.0, -1.5, 1.5),
        ("belgian_block.crg", 1001, 341, 730.0, -1.7, 1.7),
    ];
    for (name, nu, nv, u0, right, left) in cases {
        let road = crg::parse(&sample(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!((road.cross_sections(), road.v.len()), (nu, nv), "{name}");
        assert_eq!(road.u_start, u0, "{name}");
        assert!((road.v[0] - right).abs() < 1e-9 && (road.v[nv - 1] - left).abs() < 1e-9, "{name}");
        // v = ±1 m: on long sections, clear of the missing values some samples have at ±1.5 m.
        let p = road.track_lines(2.0, 0.0).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(p.left.samples().len(), nu);
    }
}

#[test]
fn the_arc_turns_by_its_end_heading() {
    let road = crg::parse(&sample("handmade_arc.crg")).unwrap();
    // REFERENCE_LINE_END_PHI = 3.125 rad, START_PHI = 0: the curvature integrates to the turn
    // between the first and the last segment heading.
    // Trapezoids between the (s, κ) points: the heading the vehicle's path integrates.
    let k = road.curvature_points();
    let turn: f64 = k.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum();
    let first = road.heading[0];
    let last = road.heading[road.heading.len() - 1];
    assert!((turn - (last - first)).abs() < 1e-9, "{turn} vs {}", last - first);
    assert!(last > 3.0, "{last}");
}

#[test]
fn the_minimalist_file_equals_its_commented_twin() {
    let a = crg::parse(&sample("handmade_straight.crg")).unwrap();
    let b = crg::parse(&sample("handmade_straight_minimalist.crg")).unwrap();
    assert_eq!(a.v, b.v);
    assert_eq!(a.z.len(), b.z.len());
    // Both mark the same values missing (NaN), and agree on all others.
    assert!(a.z.iter().zip(&b.z).all(|(x, y)| x == y || (x.is_nan() && y.is_nan())));
    assert!(a.z.iter().any(|z| z.is_nan()));
}

#[test]
fn a_track_over_the_samples_missing_values_names_their_line() {
    let bytes = sample("handmade_straight.crg");
    let text = String::from_utf8(bytes.clone()).unwrap();
    // The first record that marks the outermost right long section (v = -1.5 m, its first field)
    // missing, found here in the text.
    let marker = text.lines().position(|l| l.starts_with("$$$$")).unwrap();
    let line =
        text.lines().enumerate().skip(marker + 1).find(|(_, l)| l[..10].contains("missing")).unwrap().0 + 1;
    let road = crg::parse(&bytes).unwrap();
    // Gauge 2.6 m: the right track at v = -1.3 m interpolates towards the section at -1.5 m.
    let e = road.track_lines(2.6, 0.0).unwrap_err().to_string();
    assert!(e.starts_with(&format!("line {line}: ")), "{e}");
    assert!(e.contains("missing value (NaN)"), "{e}");
}

#[test]
fn a_file_cut_in_its_binary_data_is_truncated() {
    let bytes = sample("belgian_block.crg");
    let e = crg::parse(&bytes[..bytes.len() / 2]).unwrap_err();
    assert!(e.reason.starts_with("truncated binary data"), "{e}");
}

fn mutated(text: &str, edits: &[(usize, u8, u8)]) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for &(at, kind, byte) in edits {
        if bytes.is_empty() {
            break;
        }
        let i = at % bytes.len();
        match kind % 4 {
            0 => bytes[i] = byte,
            1 => {
                bytes.remove(i);
            }
            2 => bytes.insert(i, byte),
            _ => bytes.truncate(i),
        }
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn mutated_text_never_panics(
        which in 0usize..3,
        edits in proptest::collection::vec((any::<usize>(), any::<u8>(), prop_oneof![
            Just(b'$'), Just(b'\n'), Just(b' '), Just(b'='), Just(b'*'), Just(b'!'), Just(b'-'),
            Just(b'9'), Just(b'.'), Just(b'e'), any::<u8>()
        ]), 1..6),
        gauge in 0.1f64..4.0,
        offset in -2.0f64..2.0,
    ) {
        let name = ["handmade_curved_banked_sloped.crg", "handmade_straight.crg", "handmade_arc.crg"][which];
        let text = String::from_utf8(sample(name)).unwrap();
        let bytes = mutated(&text, &edits);
        if let Ok(road) = crg::parse(&bytes) {
            let _ = road.track_lines(gauge, offset);
            let _ = road.curvature_points();
            let _ = road.elevation(offset, gauge);
        }
    }
}
