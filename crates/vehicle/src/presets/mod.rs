//! Built-in vehicles. They are vehicle files (see [`crate::vehicle_file`]), `m113.toml` and
//! `mbt.toml` beside this file, compiled into the crate and read by the same loader as a user's
//! file. Every number's source or derivation is in the files' comments and
//! docs/vehicle-presets.md.

use std::sync::OnceLock;

use crate::VehicleParams;

/// Names accepted by [`by_name`].
pub const NAMES: &[&str] = &["m113", "mbt"];

/// The vehicle file (TOML text) of the preset called `name` (case-sensitive), if there is one.
pub fn source(name: &str) -> Option<&'static str> {
    match name {
        "m113" => Some(include_str!("m113.toml")),
        "mbt" => Some(include_str!("mbt.toml")),
        _ => None,
    }
}

/// The preset called `name` (case-sensitive), if there is one. Each file is read once per
/// process (a sweep's every run asks for its vehicle) and copied from then on.
pub fn by_name(name: &str) -> Option<VehicleParams> {
    static READ: [OnceLock<VehicleParams>; NAMES.len()] = [const { OnceLock::new() }; NAMES.len()];
    let k = NAMES.iter().position(|&n| n == name)?;
    let text = source(name)?;
    let params = READ[k].get_or_init(|| {
        crate::vehicle_file::from_toml(&format!("preset '{name}'"), text)
            .unwrap_or_else(|e| panic!("the built-in vehicle file is broken: {e}"))
    });
    Some(params.clone())
}

/// The M113 (5 road wheels a side, wheel radius 0.305 m, 63 single-pin shoes a side, ≈ 11.3 t).
pub fn m113() -> VehicleParams {
    by_name("m113").expect("m113 is a preset")
}

/// The generic 46 t main battle tank.
pub fn mbt() -> VehicleParams {
    by_name("mbt").expect("mbt is a preset")
}

#[cfg(test)]
mod reference;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle_file::tests::assert_same_bits;

    #[test]
    fn every_named_preset_exists_and_validates() {
        for name in NAMES {
            let v = by_name(name).unwrap_or_else(|| panic!("{name} missing"));
            v.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(&v.name, name);
        }
        assert!(by_name("tiger").is_none());
    }

    /// The data files hold exactly what the Rust presets computed before (the derivations are
    /// kept in `reference.rs` as the independent check).
    #[test]
    fn the_preset_files_equal_the_rust_derivations_bit_for_bit() {
        for (name, reference) in [("m113", reference::m113::m113()), ("mbt", reference::mbt::mbt())] {
            let loaded = by_name(name).unwrap();
            assert_same_bits(&loaded, &reference);
            assert_eq!(loaded, reference, "{name}");
        }
    }

    /// One ulp off in one number is caught.
    #[test]
    fn the_bit_for_bit_check_sees_one_ulp() {
        let reference = reference::mbt::mbt();
        let k = reference.stations[3].torsion_stiffness;
        let text = source("mbt").unwrap().replacen(
            &format!("= {k}"),
            &format!("= {}", f64::from_bits(k.to_bits() + 1)),
            1,
        );
        let off = crate::vehicle_file::from_toml("mbt", &text).unwrap();
        assert_ne!(off.stations[0].torsion_stiffness, k, "the edit took");
        let caught = std::panic::catch_unwind(|| assert_same_bits(&off, &reference));
        assert!(caught.is_err());
    }
}

#[cfg(test)]
mod write_files {
    /// Writes the reference presets as vehicle files into $PRESET_OUT (run by hand when a preset
    /// changes: `PRESET_OUT=/tmp cargo test -p vehicle write_preset_files -- --ignored`).
    #[test]
    #[ignore]
    fn write_preset_files() {
        let dir = std::env::var("PRESET_OUT").expect("PRESET_OUT");
        for (name, v) in [("m113", super::reference::m113::m113()), ("mbt", super::reference::mbt::mbt())] {
            std::fs::write(format!("{dir}/{name}.toml"), crate::vehicle_file::to_toml(&v)).unwrap();
        }
    }
}
