//! The single entry point against closed forms: sines through the tabulated weighting factors,
//! the vibration total value, exposure scaling, absorbed power against |H(j2πf)|², and the JSON
//! shape the CLI and summary.json promise.

use std::f64::consts::PI;

use human_load::absorbed_power::{self, analog_magnitude, METRES_PER_FOOT};
use human_load::{evaluate, Evaluation, HumanLoadError, Posture, SeatSignals, Weighting};

fn sine(amp: f64, f: f64, rate: f64, seconds: f64) -> Vec<f64> {
    (0..(rate * seconds) as usize).map(|i| amp * (2.0 * PI * f * i as f64 / rate).sin()).collect()
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got / want - 1.0).abs() < tol, "{what}: {got} vs {want}");
}

#[test]
fn sines_on_three_axes_give_the_tabulated_weighted_rms_and_total_value() {
    let rate = 400.0;
    let secs = 60.0; // long enough that the start-up transient costs < 0.3 %
    let ax = sine(0.8, 2.0, rate, secs);
    let ay = sine(0.5, 1.0, rate, secs);
    let az = sine(1.2, 5.0, rate, secs);
    let s = SeatSignals { rate_hz: rate, ax: &ax, ay: &ay, az: &az, wx: None, wy: None, wz: None };
    let r = evaluate(&s, &Evaluation::default()).unwrap();
    // Table factors: Wd(2 Hz) 0.8902, Wd(1 Hz) 1.011, Wk(5 Hz) 1.039.
    let (x, y, z) = (0.8 * 0.8902 / 2f64.sqrt(), 0.5 * 1.011 / 2f64.sqrt(), 1.2 * 1.039 / 2f64.sqrt());
    close(r.axes.x.weighted_rms, x, 0.004, "a_wx");
    close(r.axes.y.weighted_rms, y, 0.004, "a_wy");
    close(r.axes.z.weighted_rms, z, 0.004, "a_wz");
    assert_eq!(r.axes.z.weighting, Weighting::Wk);
    close(r.vibration_total_value, (x * x + y * y + z * z).sqrt(), 0.004, "VTV comfort");
    close(
        r.health.vibration_total_value,
        ((1.4 * x).powi(2) + (1.4 * y).powi(2) + z * z).sqrt(),
        0.004,
        "VTV health",
    );
    assert_eq!(r.health.dominant_axis, "z");
    // A steady sine: MTVV = a_w and VDV⁴ = 3 A_w⁴ T / 8 with A_w the weighted amplitude.
    close(r.axes.z.mtvv, z, 0.01, "MTVV of a steady sine");
    // The record's peak includes the filter's start-up transient; the crest factor of the steady
    // sine itself is √2.
    let steady: Vec<f64> = sine(1.0, 5.0, rate, 2.0);
    let m = human_load::AxisMetrics::of_weighted(Weighting::Wk, 1.0, &steady, rate);
    close(m.crest_factor, 2f64.sqrt(), 1e-4, "crest factor of a sine");
    assert!(r.axes.z.crest_factor >= 2f64.sqrt() * 0.999 && r.axes.z.crest_factor < 9.0);
    let aw_amp = z * 2f64.sqrt();
    close(r.axes.z.vdv, (3.0 * aw_amp.powi(4) * secs / 8.0).powf(0.25), 0.005, "VDV of a sine");
    assert!(!r.axes.z.additional_methods_advised);
    // Exposure: 8 h default, so A(8) = 1.0 * a_wz.
    close(r.health.a8, z, 0.004, "A(8) at 8 h");
    assert!(r.comfort.contains("uncomfortable"), "{}", r.comfort);
}

#[test]
fn exposure_scales_a8_and_vdv() {
    let rate = 200.0;
    let az = sine(1.0, 4.0, rate, 30.0);
    let zero = vec![0.0; az.len()];
    let s = SeatSignals { rate_hz: rate, ax: &zero, ay: &zero, az: &az, wx: None, wy: None, wz: None };
    let full = evaluate(&s, &Evaluation::default()).unwrap();
    let two_hours = evaluate(&s, &Evaluation { exposure_s: 7200.0, ..Evaluation::default() }).unwrap();
    close(two_hours.health.a8, full.health.a8 * 0.5, 1e-12, "A(8) for 2 h");
    close(two_hours.health.vdv_exposure, full.health.vdv_exposure * 0.25f64.powf(0.25), 1e-12, "VDV 2 h");
    close(
        full.health.vdv_exposure,
        full.health.vdv * (8.0 * 3600.0 / 30.0f64).powf(0.25),
        1e-12,
        "VDV scaling",
    );
    let standing = evaluate(&s, &Evaluation { posture: Posture::Standing, ..Evaluation::default() }).unwrap();
    assert!(standing.health.caution_zone_rms.is_none());
}

/// ISO 2631-5:2004's lumbar models and S_ed are for seated persons, like Annex B of ISO 2631-1:
/// standing, `spinal` is null in the JSON (the key stays), as the caution zones are.
#[test]
fn spinal_dose_is_seated_only_and_null_standing() {
    let rate = 400.0;
    let az = sine(3.0, 5.0, rate, 20.0);
    let zero = vec![0.0; az.len()];
    let s = SeatSignals { rate_hz: rate, ax: &zero, ay: &zero, az: &az, wx: None, wy: None, wz: None };
    let json = |posture| {
        let report = evaluate(&s, &Evaluation { posture, ..Evaluation::default() }).unwrap();
        serde_json::to_value(report).unwrap()
    };
    let seated = json(Posture::Seated);
    assert!(seated["spinal"]["sed_mpa"].as_f64().unwrap() > 0.0, "{}", seated["spinal"]);
    let standing = json(Posture::Standing);
    let object = standing.as_object().unwrap();
    assert!(object.contains_key("spinal"), "the key is kept");
    assert!(standing["spinal"].is_null(), "S_ed reported standing: {}", standing["spinal"]);
    assert!(standing["health"]["caution_zone_rms"].is_null());
    // everything else is evaluated standing as seated
    assert_eq!(standing["axes"], seated["axes"]);
}

/// A shock window over the whole record holds all its lumbar-response peaks, so its doses are the
/// record's own acceleration doses (ISO 2631-5's D_k before the daily scaling), to the bit, and its
/// compression dose is (Σ (m_k D_k)⁶)^(1/6) of them; a window over the record's first half holds
/// fewer peaks and no larger a dose.
#[test]
fn a_shock_window_over_the_whole_record_has_the_records_doses() {
    let rate = 500.0;
    let jolt = |i: usize, g: f64| {
        let t = (i % 1000) as f64 / rate;
        if t < 0.1 {
            g * (PI * t / 0.1).sin()
        } else {
            0.0
        }
    };
    let az: Vec<f64> = (0..10_000).map(|i| 9.80665 + jolt(i, 12.0)).collect();
    let ax: Vec<f64> = (0..10_000).map(|i| jolt(i + 300, 3.0)).collect();
    let ay: Vec<f64> = (0..10_000).map(|i| jolt(i + 600, -2.0)).collect();
    let windows = [
        human_load::ShockWindow { label: "all".into(), start_s: 0.0, end_s: 20.0 },
        human_load::ShockWindow { label: "first half".into(), start_s: 0.0, end_s: 10.0 },
    ];
    let report =
        human_load::evaluate_seat_record(rate, [&ax, &ay, &az], None, &Evaluation::default(), &windows)
            .unwrap();
    let spinal = report.spinal.expect("seated");
    let (all, half) = (&report.shocks[0], &report.shocks[1]);
    assert_eq!(all.acceleration_dose, spinal.acceleration_dose);
    let m = human_load::spinal::STRESS_FACTORS_MPA;
    let d = spinal.acceleration_dose;
    let sed = ((m[0] * d.x).powi(6) + (m[1] * d.y).powi(6) + (m[2] * d.z).powi(6)).powf(1.0 / 6.0);
    close(all.compression_dose_mpa, sed, 1e-12, "the whole record's compression dose");
    for (h, a) in
        [(half.acceleration_dose.x, d.x), (half.acceleration_dose.y, d.y), (half.acceleration_dose.z, d.z)]
    {
        assert!(h > 0.0 && h < a, "half {h} against the whole record's {a}");
    }
}

#[test]
fn rotation_uses_we_on_the_differentiated_angular_velocity() {
    let rate = 400.0;
    let (w0, f) = (0.05, 1.0); // rad/s at 1 Hz: angular acceleration amplitude w0 · 2π f
    let wx = sine(w0, f, rate, 40.0);
    let zero = vec![0.0; wx.len()];
    let s = SeatSignals {
        rate_hz: rate,
        ax: &zero,
        ay: &zero,
        az: &zero,
        wx: Some(&wx),
        wy: Some(&zero),
        wz: Some(&zero),
    };
    let r = evaluate(&s, &Evaluation::default()).unwrap();
    let rot = r.rotation.expect("rotation present");
    let expected = w0 * 2.0 * PI * f * 0.8798 / 2f64.sqrt(); // We(1 Hz) = 0.8798
    close(rot.x.weighted_rms, expected, 0.005, "rotational a_w");
    close(r.vibration_total_value, 0.63 * expected, 0.005, "VTV from roll alone");
}

#[test]
fn absorbed_power_of_a_sine_follows_the_transfer_function() {
    for rate in [200.0, 1000.0] {
        for f in [1.0, 2.0, 4.0, 8.0, 16.0] {
            let amp = 1.5; // m/s²
            let az = sine(amp, f, rate, 40.0);
            let mut filter = absorbed_power::filter(rate);
            let settle = (10.0 * rate) as usize;
            let out: Vec<f64> = az.iter().map(|&a| filter.process(a)).collect();
            let steady = out[settle..].iter().map(|v| v * v).sum::<f64>() / (out.len() - settle) as f64;
            let amp_ft = amp / METRES_PER_FOOT;
            let expected = analog_magnitude(f).powi(2) * amp_ft * amp_ft / 2.0;
            close(steady, expected, 0.003, &format!("absorbed power {f} Hz @ {rate} Hz"));
            // The whole-record mean includes the start-up transient: within 2 % over 40 s.
            close(absorbed_power::absorbed_power(&az, rate), expected, 0.02, "whole record");
        }
    }
}

#[test]
fn bad_input_names_the_field() {
    let a = vec![0.0; 100];
    let short = vec![0.0; 99];
    let s = SeatSignals { rate_hz: 400.0, ax: &short, ay: &a, az: &a, wx: None, wy: None, wz: None };
    let err = evaluate(&s, &Evaluation::default()).unwrap_err();
    assert_eq!(err, HumanLoadError::LengthMismatch { field: "ax", len: 99, expected: 100 });
    let mut nan = a.clone();
    nan[7] = f64::NAN;
    let s = SeatSignals { rate_hz: 400.0, ax: &a, ay: &a, az: &nan, wx: None, wy: None, wz: None };
    assert!(evaluate(&s, &Evaluation::default()).unwrap_err().to_string().starts_with("az: sample 7"));
    let s = SeatSignals { rate_hz: 100.0, ax: &a, ay: &a, az: &a, wx: None, wy: None, wz: None };
    assert!(evaluate(&s, &Evaluation::default()).unwrap_err().to_string().starts_with("rate_hz:"));
    let s = SeatSignals { rate_hz: 400.0, ax: &a, ay: &a, az: &a, wx: None, wy: None, wz: None };
    let bad = Evaluation { exposure_s: -1.0, ..Evaluation::default() };
    assert!(evaluate(&s, &bad).unwrap_err().to_string().starts_with("exposure_s:"));
}

#[test]
fn report_serialises_to_the_documented_shape() {
    let rate = 200.0;
    let az = sine(1.0, 4.0, rate, 5.0);
    let zero = vec![0.0; az.len()];
    let s = SeatSignals { rate_hz: rate, ax: &zero, ay: &zero, az: &az, wx: None, wy: None, wz: None };
    let json = serde_json::to_value(evaluate(&s, &Evaluation::default()).unwrap()).unwrap();
    for axis in ["x", "y", "z"] {
        let a = &json["axes"][axis];
        for key in ["weighting", "weighted_rms", "vdv", "mtvv", "crest_factor"] {
            assert!(!a[key].is_null(), "axes.{axis}.{key} missing: {a}");
        }
    }
    assert_eq!(json["axes"]["z"]["weighting"], "Wk");
    assert_eq!(json["axes"]["x"]["weighting"], "Wd");
    assert!(json["vibration_total_value"].is_number());
    assert!(json["comfort"].is_string());
    assert!(json["absorbed_power_w"].is_number());
    assert!(json["rotation"].is_null());
}
