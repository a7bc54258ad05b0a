//! Reports that need no scenario, as the CLI prints them with `--json` and the Python package
//! returns them: the ISO 2631 / absorbed-power evaluation of a recorded seat signal
//! (`trackride comfort`) and a vehicle's modes of vibration (`trackride modes`).
//!
//! Checks take the name the caller knows the value by (`--posture` for the CLI, `posture` for
//! Python), so each front end's messages name its own flag or argument.

use human_load::{about_rest, evaluate, ComfortReport, Evaluation, Posture, SeatSignals};
use serde_json::{json, Value};
use vehicle::{Mode, VehicleParams};

use crate::error::{Error, Result};

/// The rate the ISO 2631 weightings need at least (Hz).
pub const MIN_RATE_HZ: f64 = 200.0;

/// A posture by its name, `seated` or `standing`.
pub fn posture(key: &str, text: &str) -> Result<Posture> {
    match text {
        "seated" => Ok(Posture::Seated),
        "standing" => Ok(Posture::Standing),
        other => Err(Error::invalid(format!("{key}: '{other}' is not one of seated, standing"))),
    }
}

/// A daily exposure in hours: finite, positive and at most a day.
pub fn exposure_h(key: &str, hours: f64) -> Result<f64> {
    if !hours.is_finite() {
        return Err(Error::invalid(format!("{key}: '{hours}' is not finite")));
    }
    if hours <= 0.0 {
        return Err(Error::invalid(format!("{key}: must be positive, got {hours}")));
    }
    if hours > 24.0 {
        return Err(Error::invalid(format!("{key}: {hours} h is more than a day")));
    }
    Ok(hours)
}

/// A sample rate the weightings can use (at least [`MIN_RATE_HZ`]).
pub fn rate(key: &str, rate_hz: f64) -> Result<f64> {
    if rate_hz < MIN_RATE_HZ {
        return Err(Error::invalid(format!(
            "{key}: {rate_hz} Hz is below the {MIN_RATE_HZ} Hz the ISO 2631 weightings need"
        )));
    }
    Ok(rate_hz)
}

/// The sample rate of an evenly spaced time column `t` (Hz) of the record `name`: increasing and
/// uniform to 1e-6 relative. Rows are numbered as in a CSV file with a header (the first sample is
/// row 2).
pub fn sample_rate(name: &str, time_column: &str, t: &[f64]) -> Result<f64> {
    if t.len() < 2 {
        return Err(Error::invalid(format!("{name}: fewer than two rows")));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return Err(Error::invalid(format!("{name}: column '{time_column}' is not increasing")));
    }
    for (i, pair) in t.windows(2).enumerate() {
        let step = pair[1] - pair[0];
        if step.is_nan() || (step - dt).abs() > 1e-6 * dt.max(1e-9) + 1e-9 {
            return Err(Error::invalid(format!(
                "{name}: row {}: '{time_column}' is not evenly spaced (step {} s, expected {dt} s)",
                i + 2,
                step
            )));
        }
    }
    Ok(1.0 / dt)
}

/// A recorded seat signal: accelerations along x, y, z (m/s²) and optionally angular velocities
/// about x, y, z (rad/s), all at `rate_hz`. `name` (a file name) starts the messages.
#[derive(Debug, Clone, Copy)]
pub struct SeatRecord<'a> {
    pub name: &'a str,
    pub rate_hz: f64,
    pub accelerations: [&'a [f64]; 3],
    pub angular_velocities: Option<[&'a [f64]; 3]>,
}

/// How [`comfort`] evaluates a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComfortOptions {
    pub posture: Posture,
    /// h, the daily exposure the record stands for.
    pub exposure_h: f64,
    /// Subtract each acceleration's first sample (a static offset, such as gravity in a
    /// specific-force record) first, as `trackride run` does; angular velocities are used as given.
    pub subtract_first_sample: bool,
}

impl Default for ComfortOptions {
    fn default() -> Self {
        Self { posture: Posture::Seated, exposure_h: 8.0, subtract_first_sample: false }
    }
}

/// The ISO 2631-1/-5 and absorbed-power evaluation of a record, what `trackride comfort` reports.
pub fn comfort(record: &SeatRecord, options: &ComfortOptions) -> Result<ComfortReport> {
    let name = record.name;
    let n = record.accelerations[2].len();
    if n < 2 {
        return Err(Error::invalid(format!("{name}: fewer than two rows")));
    }
    let lengths = record.accelerations.iter().chain(record.angular_velocities.iter().flatten());
    if let Some(other) = lengths.map(|c| c.len()).find(|&len| len != n) {
        return Err(Error::invalid(format!(
            "{name}: the signals differ in length ({other} and {n} samples)"
        )));
    }
    let rest: [Vec<f64>; 3];
    let [ax, ay, az]: [&[f64]; 3] = if options.subtract_first_sample {
        rest = record.accelerations.map(about_rest);
        std::array::from_fn(|i| rest[i].as_slice())
    } else {
        record.accelerations
    };
    let rotation = record.angular_velocities;
    let signals = SeatSignals {
        rate_hz: record.rate_hz,
        ax,
        ay,
        az,
        wx: rotation.map(|w| w[0]),
        wy: rotation.map(|w| w[1]),
        wz: rotation.map(|w| w[2]),
    };
    let evaluation = Evaluation { posture: options.posture, exposure_s: options.exposure_h * 3600.0 };
    evaluate(&signals, &evaluation).map_err(|e| Error::invalid(format!("{name}: {e}")))
}

/// [`comfort`] as the JSON of `trackride comfort --json`.
pub fn comfort_json(record: &SeatRecord, options: &ComfortOptions) -> Result<Value> {
    let report = comfort(record, options)?;
    serde_json::to_value(&report).map_err(|e| Error::failed(format!("{}: comfort report: {e}", record.name)))
}

/// A forward speed to linearise at (km/h): finite and not negative.
pub fn speed_kmh(key: &str, speed_kmh: f64) -> Result<f64> {
    if !speed_kmh.is_finite() {
        return Err(Error::invalid(format!("{key}: '{speed_kmh}' is not finite")));
    }
    if speed_kmh < 0.0 {
        return Err(Error::invalid(format!("{key}: must not be negative, got {speed_kmh}")));
    }
    Ok(speed_kmh)
}

/// The modes of a vehicle (called `label` in messages) about static equilibrium on flat ground at
/// `speed_kmh`.
pub fn modes(label: &str, params: &VehicleParams, speed_kmh: f64) -> Result<Vec<Mode>> {
    vehicle::modes::analyse(params, speed_kmh / 3.6)
        .map_err(|e| Error::failed(format!("modal analysis of '{label}': {e}")))
}

/// One mode as an element of `{"modes": [...]}` (keys that scripts outside the project read): the participation
/// shares are left out, and a non-oscillating mode has `null` damped frequency and decrements.
pub fn mode_json(m: &Mode) -> Value {
    json!({
        "motion": m.motion.as_str(),
        "natural_frequency_hz": m.natural_frequency_hz,
        "damped_frequency_hz": m.damped_frequency_hz,
        "damping_ratio": m.damping_ratio,
        "decrement": m.decrement,
        "log_decrement": m.log_decrement,
    })
}

/// The JSON of `trackride modes --json`: `{"modes": [...]}`.
pub fn modes_json(modes: &[Mode]) -> Value {
    json!({ "modes": modes.iter().map(mode_json).collect::<Vec<_>>() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_key() {
        assert_eq!(
            posture("posture", "lying").unwrap_err(),
            Error::invalid("posture: 'lying' is not one of seated, standing")
        );
        assert!(exposure_h("exposure_h", 25.0).unwrap_err().to_string().contains("more than a day"));
        assert!(speed_kmh("speed_kmh", -1.0).unwrap_err().to_string().starts_with("speed_kmh: must not"));
        assert!(rate("rate", 100.0).unwrap_err().to_string().starts_with("rate: 100 Hz is below"));
    }

    #[test]
    fn sample_rate_wants_even_increasing_times() {
        assert!((sample_rate("r", "t", &[0.0, 0.5, 1.0]).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(
            sample_rate("r", "t", &[1.0, 0.0]).unwrap_err(),
            Error::invalid("r: column 't' is not increasing")
        );
        let err = sample_rate("r", "t", &[0.0, 0.1, 0.3, 0.4]).unwrap_err().to_string();
        assert!(err.starts_with("r: row 2: 't' is not evenly spaced"), "{err}");
        assert!(sample_rate("r", "t", &[0.0, f64::NAN, 2.0]).is_err());
    }

    #[test]
    fn comfort_of_a_sine_and_modes_of_a_preset() {
        let rate_hz = 400.0;
        let az: Vec<f64> =
            (0..4000).map(|i| (2.0 * std::f64::consts::PI * 5.0 * i as f64 / rate_hz).sin()).collect();
        let zero = vec![0.0; az.len()];
        let record = SeatRecord {
            name: "sine",
            rate_hz,
            accelerations: [&zero, &zero, &az],
            angular_velocities: None,
        };
        let value = comfort_json(&record, &ComfortOptions::default()).unwrap();
        let rms = value["axes"]["z"]["weighted_rms"].as_f64().unwrap();
        // Wk(5 Hz) = 1.039 (ISO 2631-1 table); 10 s leaves a start-up error below 2 %.
        assert!((rms / (1.039 / 2f64.sqrt()) - 1.0).abs() < 0.02, "{rms}");
        let short = SeatRecord { accelerations: [&zero[..3], &zero, &az], ..record };
        assert!(comfort(&short, &ComfortOptions::default())
            .unwrap_err()
            .to_string()
            .contains("differ in length"));

        let params = vehicle::presets::by_name("m113").unwrap();
        let value = modes_json(&modes("m113", &params, 0.0).unwrap());
        assert!(value["modes"].as_array().unwrap().iter().any(|m| m["motion"] == "bounce"));
    }
}
