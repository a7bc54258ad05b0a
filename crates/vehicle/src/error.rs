//! Errors of the vehicle model. Every variant names what is wrong so a caller can report it.

/// What went wrong building or running a vehicle simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    /// A vehicle parameter is out of range; `field` is its path, e.g. `stations[2].arm_length`.
    #[error("invalid vehicle parameter `{field}`: {reason}")]
    InvalidParameter { field: String, reason: String },
    /// A manoeuvre field is out of range; `field` is e.g. `speed`, `curvature[3]`.
    #[error("invalid manoeuvre `{field}`: {reason}")]
    InvalidManoeuvre { field: String, reason: String },
    /// Event number `index` (0-based, in the order given) has a bad `field`.
    #[error("invalid event {index} `{field}`: {reason}")]
    InvalidEvent { index: usize, field: String, reason: String },
    /// The integration step is unusable.
    #[error("invalid time step dt = {dt:?} s: {reason}")]
    InvalidStep { dt: f64, reason: String },
    /// The static equilibrium at the start could not be found.
    #[error("no static equilibrium at the start: {reason}")]
    NoEquilibrium { reason: String },
    /// The integration blew up (NaN, runaway motion) at simulated time `time`.
    #[error(
        "numerical divergence at t = {time:.4} s ({what}); reduce the time step dt \
         (now {dt} s, try {suggested_dt} s) or check the parameters"
    )]
    Diverged { time: f64, what: String, dt: f64, suggested_dt: f64 },
    /// The hull tilted past its static stability angle at simulated time `time` (rad, roll and
    /// pitch then, and the two angles): the vehicle is overturning, and the ride model, whose only
    /// ground contact is the tracks' and whose wheel heights cannot resolve an arm on a hull
    /// lying on its side, ends the run there.
    #[error(
        "the vehicle overturned at t = {time:.4} s (roll {:.0}°, pitch {:.0}°, past its static \
         stability angles of {:.0}° in roll and {:.0}° in pitch): thrown by the ground, not a ride",
        roll.to_degrees(), pitch.to_degrees(), roll_limit.to_degrees(), pitch_limit.to_degrees()
    )]
    Overturned { time: f64, roll: f64, pitch: f64, roll_limit: f64, pitch_limit: f64 },
    /// A vehicle file (TOML, see [`crate::vehicle_file`]) is unusable: bad syntax, an unknown or
    /// missing key, a wrong type or a bad value. `message` is one line `FILE:LINE: key ...`;
    /// `line` is the line it names, if any.
    #[error("{message}")]
    InvalidFile { line: Option<usize>, message: String },
    /// The modal analysis could not be carried out.
    #[error("modal analysis failed: {reason}")]
    Modes { reason: String },
}

impl VehicleError {
    pub(crate) fn param(field: impl Into<String>, reason: impl Into<String>) -> Self {
        VehicleError::InvalidParameter { field: field.into(), reason: reason.into() }
    }
}

/// Checks that `value` is finite and positive, naming `field` otherwise.
pub(crate) fn positive(field: &str, value: f64) -> Result<(), VehicleError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(VehicleError::param(field, format!("must be positive and finite, got {value}")));
    }
    Ok(())
}

/// Checks that `value` is finite and not negative, naming `field` otherwise.
pub(crate) fn non_negative(field: &str, value: f64) -> Result<(), VehicleError> {
    if !value.is_finite() || value < 0.0 {
        return Err(VehicleError::param(field, format!("must be finite and >= 0, got {value}")));
    }
    Ok(())
}

/// Checks that every component is finite.
pub(crate) fn finite(field: &str, values: &[f64]) -> Result<(), VehicleError> {
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(VehicleError::param(field, format!("must be finite, got {v}")));
    }
    Ok(())
}

/// m, how far any part of a vehicle (a wheel, the seat, the gauge) may lie from the hull's centre
/// of mass: twice the length of the longest tracked vehicles built. Past it a value is a typing
/// slip, and the course and the contact geometry would be sized by it.
pub const MAX_EXTENT: f64 = 25.0;

/// m, the largest rolling radius (a wheel's radius plus the shoe's thickness): the envelope of the
/// ground is precomputed with a margin of that radius, so it bounds that table; twice the largest
/// idlers and road wheels fitted to tracked vehicles.
pub const MAX_ROLLING_RADIUS: f64 = 2.0;

/// Checks that every component is finite and within [`MAX_EXTENT`] of the centre of mass.
pub(crate) fn within_extent(field: &str, values: &[f64]) -> Result<(), VehicleError> {
    finite(field, values)?;
    if let Some(v) = values.iter().find(|v| v.abs() > MAX_EXTENT) {
        return Err(VehicleError::param(
            field,
            format!("must be within {MAX_EXTENT} m of the hull's centre of mass, got {v} m"),
        ));
    }
    Ok(())
}

/// Checks that a length is positive, finite and at most `max` metres.
pub(crate) fn positive_length(field: &str, value: f64, max: f64) -> Result<(), VehicleError> {
    positive(field, value)?;
    if value > max {
        return Err(VehicleError::param(field, format!("must be at most {max} m, got {value} m")));
    }
    Ok(())
}
