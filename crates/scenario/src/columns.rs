//! The row of a run: its columns in order (fixed by the project's interface: timeseries.csv,
//! the Parquet file, the Python package's timeseries and the sweep all use this layout).

/// The first columns of timeseries.csv in this order: an interface that tools outside the project read.
pub const BASE_COLUMNS: [&str; 15] = [
    "t",
    "s",
    "speed",
    "hull_x",
    "hull_y",
    "hull_z",
    "roll",
    "pitch",
    "yaw",
    "driver_ax",
    "driver_ay",
    "driver_az",
    "driver_wx",
    "driver_wy",
    "driver_wz",
];

/// Hull angular acceleration columns, after [`BASE_COLUMNS`].
pub const HULL_ALPHA_COLUMNS: [&str; 3] = ["hull_alpha_x", "hull_alpha_y", "hull_alpha_z"];

/// Index of `s` (path distance) in a row.
pub const DISTANCE: usize = 1;
/// Index of `speed` in a row.
pub const SPEED: usize = 2;
/// Index of `driver_ax` in a row; the six seat channels follow it.
pub const SEAT_START: usize = 9;
/// Names of the six seat channels, in row order.
pub const SEAT_CHANNELS: [&str; 6] =
    ["driver_ax", "driver_ay", "driver_az", "driver_wx", "driver_wy", "driver_wz"];

/// Name of road wheel `index` (0 = front) on a side: `L1`, `R3`, ...
pub fn wheel_label(left: bool, index: usize) -> String {
    format!("{}{}", if left { 'L' } else { 'R' }, index + 1)
}

/// Every column of timeseries.csv for wheels labelled `wheels` (see [`wheel_label`]).
pub fn columns(wheels: &[String]) -> Vec<String> {
    let mut cols: Vec<String> =
        BASE_COLUMNS.iter().chain(HULL_ALPHA_COLUMNS.iter()).map(|c| c.to_string()).collect();
    for w in wheels {
        cols.push(format!("w{w}_travel"));
        cols.push(format!("w{w}_force"));
        cols.push(format!("w{w}_contact"));
    }
    cols
}

/// Columns per wheel in a row (travel, force, contact).
pub const PER_WHEEL: usize = 3;
/// Index of the first wheel column in a row.
pub const WHEEL_START: usize = BASE_COLUMNS.len() + HULL_ALPHA_COLUMNS.len();

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_layout_starts_with_the_fixed_columns() {
        let cols = columns(&[wheel_label(true, 0), wheel_label(false, 0)]);
        // the fixed interface, spelled out rather than taken from the constant
        let fixed = [
            "t",
            "s",
            "speed",
            "hull_x",
            "hull_y",
            "hull_z",
            "roll",
            "pitch",
            "yaw",
            "driver_ax",
            "driver_ay",
            "driver_az",
            "driver_wx",
            "driver_wy",
            "driver_wz",
        ];
        assert_eq!(&cols[..15], &fixed.map(String::from));
        assert_eq!(cols[SEAT_START], "driver_ax");
        assert_eq!((cols[DISTANCE].as_str(), cols[SPEED].as_str()), ("s", "speed"));
        assert_eq!(
            &cols[WHEEL_START..],
            ["wL1_travel", "wL1_force", "wL1_contact", "wR1_travel", "wR1_force", "wR1_contact"]
        );
    }
}
