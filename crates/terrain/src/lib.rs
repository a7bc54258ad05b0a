//! The support surface under the tracks: elevation profiles for the left and right track lines.
//!
//! A [`Profile`] holds two uniformly sampled [`TrackProfile`]s, `gauge` metres apart, as elevation
//! `z(s)` (m) along the path distance `s` (m). Queries used by the vehicle model every step (point
//! elevation, slope, and the mean over a track footprint) are O(1).
//!
//! Profiles come from:
//! - [`ProfileBuilder`]: a base (flat, random, or an existing profile) plus discrete [`Feature`]s
//!   (half-round, trapezoid, ditch, step, washboard, grade) placed on one or both tracks;
//! - [`RandomProfile::generate`]: ISO 8608 random roughness ([`Roughness`]: a class, a given
//!   Gd(n0) and waviness, or a target RMS by a named [`RmsDefinition`]), the two tracks
//!   correlated by the isotropic-surface coherence ([`iso8608::isotropic_coherency`]);
//! - [`import::parse_csv`]: measured or external courses (`s,z` or `s,z_left,z_right`).
//!
//! [`analysis::analyse`] gives the Welch PSD in ISO 8608 units, the fitted Gd(n0) and class, the
//! waviness and the RMS elevation.
//!
//! Not for: 3-D terrain meshes, soil mechanics (sinkage, shear) or deformable ground; the ground
//! here is rigid and known along two lines. No file I/O: the CLI reads and writes files.
//!
//! ```
//! use terrain::{analysis, IsoClass, RandomProfile, Roughness};
//! let road = RandomProfile::new(Roughness::Class { class: IsoClass::C }).with_seed(7);
//! let profile = road.generate(2.159, 2000.0, 0.05).unwrap();
//! let z = profile.left.footprint_mean(500.0, 0.3);
//! assert!(z.abs() < 0.5);
//! let fitted = analysis::analyse(&profile, &Default::default()).unwrap();
//! assert_eq!(fitted.left.class, IsoClass::C);
//! ```

pub mod analysis;
pub mod crg;
pub mod envelope;
pub mod error;
pub mod feature;
pub mod features;
pub mod import;
pub mod iso8608;
pub mod profile;
pub mod roughness;
pub mod span_peaks;

pub use envelope::RollingEnvelope;
pub use error::TerrainError;
pub use features::{Base, Feature, OnTracks, PlacedFeature, Placement, ProfileBuilder};
pub use iso8608::{IsoClass, RandomProfile, Roughness, TrackCorrelation};
pub use profile::{CellGrid, Profile, Track, TrackProfile, MAX_LENGTH, MAX_SAMPLES};
pub use roughness::{NrmmBand, RmsDefinition};
pub use span_peaks::SpanPeaks;
