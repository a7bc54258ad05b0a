//! The FMU's variables and its modelDescription.xml, both from the scenario's row layout
//! (`scenario::columns`), so the outputs are exactly timeseries.csv's columns.
//!
//! Value references are stable (docs/fmu.md):
//! - outputs (Real): the column's index in timeseries.csv, `s` = 1, `speed` = 2, ... (column 0,
//!   `t`, is the FMU's own time, not an output); the per-wheel columns follow the base ones, so a
//!   vehicle with more wheels only adds references;
//! - Real inputs from [`SPEED_COMMAND_KMH`] (1000) on, Boolean variables from [`FIRE`] (1100) on.

/// The modelIdentifier: the FMU's library is `binaries/linux64/trackride.so`.
pub const MODEL_IDENTIFIER: &str = "trackride";
/// The scenario file inside the FMU's `resources/` folder.
pub const SCENARIO_FILE: &str = "scenario.toml";

/// km/h, Real input: the speed the vehicle is commanded to; negative (the start value) follows
/// the scenario's `[motion]` speed profile.
pub const SPEED_COMMAND_KMH: u32 = 1000;
/// 1, Real input, 0..1: the accelerator pedal (with `use_driver_inputs`).
pub const THROTTLE: u32 = 1001;
/// 1, Real input, 0..1: the brake pedal (with `use_driver_inputs`).
pub const BRAKE: u32 = 1002;
/// 1, Real input, −1 (full right) .. 1 (full left) (with `use_driver_inputs`).
pub const STEERING: u32 = 1003;
/// Boolean input: a rising edge fires the gun.
pub const FIRE: u32 = 1100;
/// Boolean parameter: the pedals and steering drive in place of the speed command and the
/// scenario's path.
pub const USE_DRIVER_INPUTS: u32 = 1101;

/// A Real input: value reference, name, start, range, description.
pub struct RealInput {
    pub vr: u32,
    pub name: &'static str,
    pub start: f64,
    pub range: Option<(f64, f64)>,
    pub description: &'static str,
}

/// The Real inputs in value-reference order.
pub const REAL_INPUTS: [RealInput; 4] = [
    RealInput {
        vr: SPEED_COMMAND_KMH,
        name: "speed_command_kmh",
        start: -1.0,
        range: None,
        description:
            "km/h, commanded speed (used unless use_driver_inputs); negative: the scenario's speed profile",
    },
    RealInput {
        vr: THROTTLE,
        name: "throttle",
        start: 0.0,
        range: Some((0.0, 1.0)),
        description: "accelerator pedal, 0 released .. 1 full (with use_driver_inputs)",
    },
    RealInput {
        vr: BRAKE,
        name: "brake",
        start: 0.0,
        range: Some((0.0, 1.0)),
        description: "brake pedal, 0 released .. 1 full (with use_driver_inputs)",
    },
    RealInput {
        vr: STEERING,
        name: "steering",
        start: 0.0,
        range: Some((-1.0, 1.0)),
        description: "steering, -1 full right .. 1 full left (with use_driver_inputs)",
    },
];

/// Outputs: (value reference, column name) for every column but `t`.
pub fn outputs(columns: &[String]) -> Vec<(u32, &str)> {
    columns.iter().enumerate().skip(1).map(|(i, c)| (i as u32, c.as_str())).collect()
}

/// What the description says about the scenario besides its columns.
pub struct Experiment {
    /// Shown as the model's name.
    pub name: String,
    /// s, the scenario's duration (the default stop time).
    pub duration: f64,
    /// s, the scenario's output period (the default communication step).
    pub output_period: f64,
}

/// The FMU's GUID: a hash of what the library's behaviour depends on (the scenario file as
/// packed, the columns, the crate's version), so that a library and a description from different
/// exports refuse each other at instantiation.
pub fn guid(scenario_text: &str, columns: &[String]) -> String {
    // 128-bit FNV-1a: not cryptographic, only a fingerprint
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    let prime: u128 = 0x0000000001000000000000000000013B;
    let mut feed = |bytes: &[u8]| {
        for &b in bytes {
            h ^= b as u128;
            h = h.wrapping_mul(prime);
        }
        h ^= 0xff;
        h = h.wrapping_mul(prime);
    };
    feed(env!("CARGO_PKG_VERSION").as_bytes());
    feed(scenario_text.as_bytes());
    for c in columns {
        feed(c.as_bytes());
    }
    let hex = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..])
}

/// modelDescription.xml for a scenario with `columns` (see [`columns::columns`]).
pub fn model_description(experiment: &Experiment, columns: &[String], guid: &str) -> String {
    use std::fmt::Write as _;
    let mut x = String::new();
    // writing into a String cannot fail
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{guid}" description="trackride ride model: tracked vehicle over the scenario's terrain, driver's-seat signals as outputs" generationTool="trackride {}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        escape(&experiment.name),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
    );
    x.push_str("  <LogCategories>\n");
    x.push_str(r#"    <Category name="logStatusWarning" description="a press of fire ignored (no gun, reloading)"/>"#);
    x.push('\n');
    x.push_str(r#"    <Category name="logStatusError" description="a bad input, communication step or failed step"/>"#);
    x.push('\n');
    x.push_str("  </LogCategories>\n");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="{}" stepSize="{}"/>"#,
        experiment.duration, experiment.output_period
    );
    x.push_str("  <ModelVariables>\n");
    let outputs = outputs(columns);
    for (vr, name) in &outputs {
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{vr}" causality="output" variability="continuous" description="timeseries.csv column {vr}"><Real/></ScalarVariable>"#,
            escape(name)
        );
    }
    for input in &REAL_INPUTS {
        let range = match input.range {
            Some((lo, hi)) => format!(r#" min="{lo}" max="{hi}""#),
            None => String::new(),
        };
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="input" variability="continuous" description="{}"><Real start="{}"{range}/></ScalarVariable>"#,
            input.name,
            input.vr,
            escape(input.description),
            input.start
        );
    }
    let _ = writeln!(
        x,
        r#"    <ScalarVariable name="fire" valueReference="{FIRE}" causality="input" variability="discrete" description="a rising edge fires the gun (at the scenario's first fire event's aim, else level ahead)"><Boolean start="false"/></ScalarVariable>"#
    );
    let _ = writeln!(
        x,
        r#"    <ScalarVariable name="use_driver_inputs" valueReference="{USE_DRIVER_INPUTS}" causality="parameter" variability="fixed" initial="exact" description="throttle, brake and steering drive in place of speed_command_kmh and the scenario's path"><Boolean start="false"/></ScalarVariable>"#
    );
    x.push_str("  </ModelVariables>\n");
    x.push_str("  <ModelStructure>\n    <Outputs>\n");
    // outputs are the first variables: index k (1-based) is the output of column k
    for k in 1..=outputs.len() {
        let _ = writeln!(x, r#"      <Unknown index="{k}"/>"#);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for k in 1..=outputs.len() {
        let _ = writeln!(x, r#"      <Unknown index="{k}"/>"#);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// Text as an XML attribute value.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use scenario::columns;

    use super::*;

    #[test]
    fn outputs_are_the_columns_after_t_with_their_index_as_reference() {
        let cols = columns::columns(&[columns::wheel_label(true, 0), columns::wheel_label(false, 0)]);
        let out = outputs(&cols);
        assert_eq!(out[0], (1, "s"));
        assert_eq!(out.len(), cols.len() - 1);
        assert!(out.iter().all(|(vr, name)| cols[*vr as usize] == *name));
        // the inputs' references stay clear of any vehicle's columns
        assert!(columns::WHEEL_START + columns::PER_WHEEL * vehicle::MAX_WHEELS < SPEED_COMMAND_KMH as usize);
    }

    #[test]
    fn guid_is_stable_and_depends_on_the_scenario() {
        let cols = vec!["t".to_string(), "s".to_string()];
        let a = guid("duration = 1", &cols);
        assert_eq!(a, guid("duration = 1", &cols));
        assert_ne!(a, guid("duration = 2", &cols));
        assert_eq!(a.len(), 38);
    }
}
