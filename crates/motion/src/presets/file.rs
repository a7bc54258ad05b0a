//! Platform files: a [`Platform`] as TOML text, and back. The built-in presets are such files,
//! compiled in; `trackride --platform-file` reads the user's own.
//!
//! Layout (every key required, SI units; docs/motion.md, "Platform files"):
//! `name`, `description`; `[geometry]` as [`JointGeometry`]; `[actuator]` as
//! [`ActuatorLimits`]; `[limits]` as [`AxisLimits`].

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::{ActuatorLimits, Platform};
use crate::hexapod::{Hexapod, HexapodError, JointGeometry};
use crate::limits::AxisLimits;

/// A platform file as written, before validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformFile {
    pub name: String,
    pub description: String,
    pub geometry: JointGeometry,
    pub actuator: ActuatorLimits,
    pub limits: AxisLimits,
}

/// A value of a platform file that is out of range: `key` is its path in the file, e.g.
/// `geometry.leg_max` or `limits.velocity`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct PlatformFileError {
    pub key: String,
    pub message: String,
}

impl PlatformFile {
    /// The platform this file describes, every value checked.
    pub fn to_platform(&self) -> Result<Platform, PlatformFileError> {
        let hexapod = Hexapod::from_joints(self.geometry).map_err(|e| match e {
            HexapodError::InvalidGeometry { field, requirement, value } => PlatformFileError {
                key: format!("geometry.{field}"),
                message: format!("must be {requirement}, got {value}"),
            },
            other => PlatformFileError { key: "geometry".into(), message: other.to_string() },
        })?;
        self.limits.validate().map_err(|e| PlatformFileError {
            key: format!("limits.{}", e.field),
            message: format!("item {} ({}) must be {}, got {}", e.axis + 1, e.dof, e.requirement, e.value),
        })?;
        for (key, value) in
            [("velocity", self.actuator.velocity), ("acceleration", self.actuator.acceleration)]
        {
            if !(value.is_finite() && value > 0.0) {
                return Err(PlatformFileError {
                    key: format!("actuator.{key}"),
                    message: format!("must be positive and finite, got {value}"),
                });
            }
        }
        if self.name.trim().is_empty() {
            return Err(PlatformFileError { key: "name".into(), message: "must not be empty".into() });
        }
        Ok(Platform {
            name: self.name.clone(),
            description: self.description.clone(),
            hexapod,
            actuator: self.actuator,
            limits: self.limits,
        })
    }
}

/// Parses and checks platform-file text. Structural errors (unknown or missing keys, wrong types)
/// come as the TOML parser's error, value errors as a [`PlatformFileError`].
pub fn parse(text: &str) -> Result<Platform, ParseError> {
    let file: PlatformFile = toml::from_str(text).map_err(ParseError::Toml)?;
    file.to_platform().map_err(ParseError::Value)
}

/// Why platform-file text was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParseError {
    #[error("{0}")]
    Toml(toml::de::Error),
    #[error("{0}")]
    Value(PlatformFileError),
}

/// Shortest text that parses back to exactly `x` (Rust's float formatting round-trips).
fn float(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'n', 'i']) {
        s
    } else {
        format!("{s}.0")
    }
}

fn list<const N: usize>(values: &[f64; N]) -> String {
    let items: Vec<String> = values.iter().map(|v| float(*v)).collect();
    format!("[{}]", items.join(", "))
}

fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

impl Platform {
    /// This platform as a platform file; [`parse`] of the text gives back an identical platform,
    /// bit for bit.
    pub fn to_toml(&self) -> String {
        let g = self.hexapod.params();
        let joints = |j: &[[f64; 3]; 6]| -> String {
            let rows: Vec<String> = j.iter().map(|p| format!("    {},\n", list(p))).collect();
            format!("[\n{}]", rows.concat())
        };
        let l = &self.limits;
        format!(
            "name = {}\ndescription = {}\n\n[geometry]\nbase_joints = {}\nplatform_joints = {}\n\
             neutral_height = {}\nleg_min = {}\nleg_max = {}\nmax_base_joint_angle = {}\n\
             max_platform_joint_angle = {}\n\n[actuator]\nvelocity = {}\nacceleration = {}\n\n[limits]\n\
             excursion_min = {}\nexcursion_max = {}\nvelocity = {}\nacceleration_min = {}\n\
             acceleration_max = {}\n",
            toml_string(&self.name),
            toml_string(&self.description),
            joints(&g.base_joints),
            joints(&g.platform_joints),
            float(g.neutral_height),
            float(g.leg_min),
            float(g.leg_max),
            float(g.max_base_joint_angle),
            float(g.max_platform_joint_angle),
            float(self.actuator.velocity),
            float(self.actuator.acceleration),
            list(&l.excursion_min),
            list(&l.excursion_max),
            list(&l.velocity),
            list(&l.acceleration_min),
            list(&l.acceleration_max),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    #[test]
    fn the_written_file_reads_back_bit_for_bit() {
        let p = presets::default_platform();
        let back = parse(&p.to_toml()).unwrap();
        assert_eq!(back, p);
        // Values whose shortest form has an exponent, or no fraction, survive too.
        let mut odd = p.clone();
        odd.actuator.velocity = 1e-7 + 0.1;
        odd.actuator.acceleration = 12.0;
        odd.description = "quote \" and \\ and tab\t".into();
        let back = parse(&odd.to_toml()).unwrap();
        assert_eq!(back, odd);
        assert_eq!(back.actuator.velocity.to_bits(), odd.actuator.velocity.to_bits());
    }

    #[test]
    fn value_errors_name_the_key() {
        let text = presets::DEFAULT_PLATFORM_TOML.replace("leg_max = 1.248", "leg_max = 0.5");
        let e = parse(&text).unwrap_err().to_string();
        assert!(e.starts_with("geometry.leg_max: must be greater than leg_min"), "{e}");
        let text = presets::DEFAULT_PLATFORM_TOML.replace("velocity = 0.5\n", "velocity = -1.0\n");
        assert_eq!(
            parse(&text).unwrap_err().to_string(),
            "actuator.velocity: must be positive and finite, got -1"
        );
        let text = presets::DEFAULT_PLATFORM_TOML.replace("leg_min", "leg_minimum");
        assert!(matches!(parse(&text), Err(ParseError::Toml(_))));
    }
}
