//! [`PerAxis`]: three values of one kind, one per body axis (x forward, y left, z up; ISO 8855 /
//! ISO 2631), serialised as an object keyed `"x"`, `"y"`, `"z"`.
//!
//! The one per-axis container the crates share, so a per-axis result reads and serialises the same
//! wherever it comes from. Not a vector type: there is no arithmetic on it; use `nalgebra` for
//! vectors and rotations.
//!
//! ```
//! use numerics::per_axis::PerAxis;
//! let peaks = PerAxis::from_array([1.5, -2.0, 9.0]).map(f64::abs);
//! assert_eq!(peaks, PerAxis { x: 1.5, y: 2.0, z: 9.0 });
//! assert_eq!(peaks.named()[2], ("z", &9.0));
//! ```

use serde::Serialize;

/// The axis names in order, as the serialised keys spell them.
pub const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// Three values, one per axis (x forward, y left, z up), keyed "x", "y", "z" when serialised.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PerAxis<T> {
    pub x: T,
    pub y: T,
    pub z: T,
}

impl<T> PerAxis<T> {
    /// From `[x, y, z]`.
    pub fn from_array([x, y, z]: [T; 3]) -> Self {
        Self { x, y, z }
    }

    /// Applies `f` to each value, in the order x, y, z.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> PerAxis<U> {
        PerAxis { x: f(self.x), y: f(self.y), z: f(self.z) }
    }

    /// `[("x", &x), ("y", &y), ("z", &z)]`.
    pub fn named(&self) -> [(&'static str, &T); 3] {
        [(AXIS_NAMES[0], &self.x), (AXIS_NAMES[1], &self.y), (AXIS_NAMES[2], &self.z)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_array_and_map_keep_the_axis_order() {
        let v = PerAxis::from_array([1, 2, 3]).map(|a| 10 * a);
        assert_eq!((v.x, v.y, v.z), (10, 20, 30));
        let names: Vec<_> = v.named().iter().map(|(n, a)| format!("{n}{a}")).collect();
        assert_eq!(names, ["x10", "y20", "z30"]);
    }

    #[test]
    fn serialises_as_an_object_keyed_x_y_z() {
        let json = serde_json::to_string(&PerAxis { x: 1.5, y: -2.0, z: 0.25 }).unwrap();
        assert_eq!(json, r#"{"x":1.5,"y":-2.0,"z":0.25}"#);
    }
}
