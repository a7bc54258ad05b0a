//! The ISO 8041-1 burst test of the weighting and the metrics (r.m.s., VDV, MTVV).
//!
//! Test signal (ISO 8041-1:2017 clause 5.9, Table 6, Figure 3; transcribed in phonometry,
//! https://github.com/jmrplens/phonometry, src/phonometry/vibration/human/signal_burst.py): a
//! saw-tooth of amplitude 1 m/s² at 100 rad/s starting at an upward zero crossing,
//! `x = 2 frac(u + ½) − 1`, `u = f (t − t_start)`, for a whole number of cycles; bursts at
//! 1, 11, …, 51 s in a 60 s record, or continuous from t = 0. The weighting starts from rest;
//! r.m.s. and VDV over the 60 s, MTVV with τ = 1 s. The signal is generated here from that
//! definition, not by the crate.
//!
//! Two checks: against the standard's Table 8 values within the standard's tolerances, and
//! against an independent exact analog computation (tests/data/gen_burst.py → burst.csv) within
//! the discretisation error of sampling at the test rate.
//!
//! Measured deviations: `cargo test -p human-load --test burst -- --nocapture`.

use human_load::metrics::{mtvv_exponential, mtvv_linear, rms, vdv, RUNNING_RMS_TAU_S};
use human_load::weighting::WeightingDefinition;
use human_load::Weighting;

const FREQUENCY_HZ: f64 = 100.0 / (2.0 * std::f64::consts::PI);
const RECORD_S: f64 = 60.0;
const FIRST_BURST_S: f64 = 1.0;
const REPEAT_S: f64 = 10.0;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Burst {
    Cycles(u32),
    Continuous,
}

impl Burst {
    fn parse(text: &str) -> Burst {
        match text {
            "continuous" => Burst::Continuous,
            n => Burst::Cycles(n.parse().unwrap()),
        }
    }
}

/// The network under test: the crate's Wk, or its band-limiting sections alone (Table 8's
/// band-limiting row).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Network {
    Wk,
    BandLimiting,
}

impl Network {
    fn parse(text: &str) -> Network {
        match text {
            "Wk" => Network::Wk,
            "band-limiting" => Network::BandLimiting,
            other => panic!("unknown network {other}"),
        }
    }

    fn definition(self) -> WeightingDefinition {
        let wk = Weighting::Wk.definition();
        match self {
            Network::Wk => wk,
            Network::BandLimiting => {
                WeightingDefinition { f3_hz: f64::INFINITY, f4_hz: f64::INFINITY, step: None, ..wk }
            }
        }
    }
}

/// r.m.s., VDV, MTVV linear, MTVV exponential.
type Values = [f64; 4];
const NAMES: [&str; 4] = ["r.m.s.", "VDV", "MTVV linear", "MTVV exponential"];

/// ISO 8041-1:2017 Table 8 (via the phonometry transcription,
/// tests/reference_data/vibration.py), values for 1 m/s² amplitude.
const TABLE_8: [(Network, Burst, Values); 7] = [
    (Network::Wk, Burst::Cycles(1), [0.0299, 0.323, 0.0944, 0.0922]),
    (Network::Wk, Burst::Cycles(2), [0.0411, 0.380, 0.130, 0.125]),
    (Network::Wk, Burst::Cycles(4), [0.0577, 0.455, 0.182, 0.171]),
    (Network::Wk, Burst::Cycles(8), [0.0814, 0.543, 0.257, 0.228]),
    (Network::Wk, Burst::Cycles(16), [0.115, 0.648, 0.363, 0.289]),
    (Network::Wk, Burst::Continuous, [0.362, 1.15, 0.364, 0.363]),
    (Network::BandLimiting, Burst::Cycles(1), [0.0433, 0.498, 0.137, 0.135]),
];

/// ISO 8041-1 5.9 tolerances: 10 % for r.m.s. and MTVV, 12 % for VDV.
const STANDARD_TOLERANCE: Values = [0.10, 0.12, 0.10, 0.10];

/// The saw-tooth burst signal sampled at `rate_hz`: the value of the standard's continuous
/// signal at each sample time.
fn test_signal(burst: Burst, rate_hz: f64) -> Vec<f64> {
    let n = (RECORD_S * rate_hz).round() as usize;
    let (starts, length_s): (Vec<f64>, f64) = match burst {
        Burst::Continuous => (vec![0.0], RECORD_S),
        Burst::Cycles(c) => {
            let starts = (0..).map(|k| FIRST_BURST_S + REPEAT_S * k as f64);
            (starts.take_while(|&s| s < RECORD_S).collect(), f64::from(c) / FREQUENCY_HZ)
        }
    };
    (0..n)
        .map(|i| {
            let t = i as f64 / rate_hz;
            match starts.iter().find(|&&s| t >= s && t < s + length_s) {
                Some(&s) => {
                    let u = FREQUENCY_HZ * (t - s) + 0.5;
                    2.0 * (u - u.floor()) - 1.0
                }
                None => 0.0,
            }
        })
        .collect()
}

fn measure(network: Network, burst: Burst, rate_hz: f64) -> Values {
    let x = test_signal(burst, rate_hz);
    let aw = match network {
        // The public path every caller takes.
        Network::Wk => Weighting::Wk.filter(rate_hz).unwrap().apply(&x),
        Network::BandLimiting => {
            let mut aw = vec![0.0; x.len()];
            network.definition().digital(rate_hz).process_slice(&x, &mut aw);
            aw
        }
    };
    [
        rms(&aw),
        vdv(&aw, rate_hz),
        mtvv_linear(&aw, rate_hz, RUNNING_RMS_TAU_S),
        mtvv_exponential(&aw, rate_hz, RUNNING_RMS_TAU_S),
    ]
}

/// burst.csv: the exact analog response (gen_burst.py).
fn scipy_reference() -> Vec<(Network, Burst, Values)> {
    let text = include_str!("data/burst.csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some("weighting,cycles,rms,vdv,mtvv_linear,mtvv_exponential"));
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            let values: Vec<f64> = cells[2..].iter().map(|c| c.parse().unwrap()).collect();
            (Network::parse(cells[0]), Burst::parse(cells[1]), values.try_into().unwrap())
        })
        .collect()
}

fn deviations(got: &Values, want: &Values) -> Values {
    std::array::from_fn(|k| got[k] / want[k] - 1.0)
}

#[test]
fn the_test_signal_follows_figure_3() {
    let rate = 100_000.0;
    let x = test_signal(Burst::Cycles(2), rate);
    let at = |t: f64| x[(t * rate).round() as usize];
    let half = 0.5 / FREQUENCY_HZ;
    assert_eq!(at(0.5), 0.0);
    // Upward zero crossing at the start, a ramp to +1, the fall to −1 at each half cycle, a ramp
    // back to 0 at the end of the second cycle, and nothing until the next burst at 11 s.
    assert!(at(1.0).abs() < 1e-12);
    assert!((at(1.0 + half / 2.0) - 0.5).abs() < 1e-3);
    assert!(at(1.0 + half - 2e-5) > 0.999);
    assert!(at(1.0 + half + 2e-5) < -0.999);
    assert!(at(1.0 + 3.0 * half - 2e-5) > 0.999);
    assert!(at(1.0 + 4.0 * half - 2e-5) > -1e-3);
    assert_eq!(at(1.0 + 4.0 * half + 2e-5), 0.0);
    assert!((at(11.0 + half / 2.0) - 0.5).abs() < 1e-3);
    let burst_starts = x.windows(2).filter(|w| w[0] == 0.0 && w[1] > 0.0).count();
    assert_eq!(burst_starts, 6);
    let continuous = test_signal(Burst::Continuous, 1000.0);
    let falls = continuous.windows(2).filter(|w| w[1] - w[0] < -1.0).count();
    assert_eq!(falls, (RECORD_S * FREQUENCY_HZ - 0.5).ceil() as usize);
}

/// Observed: within 0.62 % at every rate (worst: 2-cycle VDV at 1 kHz, 0.3824 vs 0.380), far
/// inside the 10 % / 12 %; up to 0.34 % of it is the table's own 3-digit rounding (the exact
/// analog value is 0.3813).
#[test]
fn table_8_within_the_standards_tolerances() {
    for rate in [1000.0, 2000.0, 5000.0] {
        for (network, burst, table) in TABLE_8 {
            let ours = measure(network, burst, rate);
            let dev = deviations(&ours, &table);
            eprintln!("{rate} Hz {network:?} {burst:?}: ours {ours:.5?} table {table:?} dev {dev:+.4?}");
            for k in 0..4 {
                assert!(
                    dev[k].abs() <= STANDARD_TOLERANCE[k],
                    "{} {network:?} {burst:?} at {rate} Hz: {} vs Table 8 {}",
                    NAMES[k],
                    ours[k],
                    table[k]
                );
            }
        }
    }
}

/// Against the exact analog response, to 0.5 % × (1 kHz / rate). Two errors, both shrinking with
/// the rate, separate the crate from the analog values:
/// - sampling the saw-tooth: each fall lands somewhere inside a sample interval, and what lies
///   above Nyquist aliases. scipy's own bilinear Wk on the same samples is off by up to 0.29 %,
///   0.11 %, 0.04 % at 1, 2, 5 kHz (`python3 tests/data/gen_burst.py --sampling`, all rows);
/// - the crate's |W| error at the saw-tooth's first six harmonics (15.9–95 Hz): Wk below
///   0.19 %, 0.06 %, 0.01 %; band-limiting alone below 0.54 %, 0.15 %, 0.02 %.
///
/// Observed: at most 0.29 % (1 kHz, band-limiting VDV; Wk rows 0.28 %), 0.16 %, 0.03 %.
#[test]
fn burst_matches_the_exact_analog_response() {
    let reference = scipy_reference();
    assert_eq!(reference.len(), TABLE_8.len());
    for rate in [1000.0, 2000.0, 5000.0] {
        let tolerance = 0.005 * 1000.0 / rate;
        for &(network, burst, want) in &reference {
            let ours = measure(network, burst, rate);
            let dev = deviations(&ours, &want);
            eprintln!("{rate} Hz {network:?} {burst:?}: ours {ours:.5?} scipy {want:.5?} dev {dev:+.5?}");
            for k in 0..4 {
                assert!(
                    dev[k].abs() <= tolerance,
                    "{} {network:?} {burst:?} at {rate} Hz: {} vs exact analog {} ({:+.3} %)",
                    NAMES[k],
                    ours[k],
                    want[k],
                    100.0 * dev[k]
                );
            }
        }
    }
}
