//! Random road and cross-country profiles per ISO 8608: roughness classes, spectral synthesis with
//! random phases, and left/right tracks correlated by the isotropic-surface coherence.
//!
//! Displacement PSD (one-sided, m³ = m² per cycle/m): `Gd(n) = Gd(n0)·(n/n0)^(-w)`, n0 = 0.1
//! cycles/m. The classes A…H have the geometric-mean `Gd(n0) = 16e-6·4^i` m³ (i = 0 for A) and w = 2;
//! class i spans `[8e-6·4^i·2, 32e-6·4^i)`, i.e. the boundaries lie at `32e-6·4^(i-1)` m³.
//!
//! Synthesis: on the FFT frequency grid `n_k = k/(M·Δs)` every line inside the band gets the
//! amplitude `A_k = sqrt(2·Gd(n_k)·Δn)` (a cosine's variance is A²/2) and a uniformly random phase;
//! an inverse real FFT of size M (≥ the number of samples) sums all cosines at once. The right
//! track's coefficient is `γ(n)·X1 + sqrt(1 - γ²)·X2` from the left's `X1` and an independent `X2`,
//! so both tracks have the same PSD and their coherence is γ²: see [`isotropic_coherency`]. A
//! course set by NRMM's roughness measure weights each line by the measure's band
//! ([`Roughness::Rms`]).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use realfft::num_complex::Complex;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use crate::error::{require_non_negative, require_positive, TerrainError};
use crate::profile::{Profile, TrackProfile};
use crate::roughness::RmsDefinition;

/// ISO 8608 reference spatial frequency, cycles/m.
pub const N0: f64 = 0.1;

/// ISO 8608 roughness class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum IsoClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl IsoClass {
    pub const ALL: [IsoClass; 8] = [
        IsoClass::A,
        IsoClass::B,
        IsoClass::C,
        IsoClass::D,
        IsoClass::E,
        IsoClass::F,
        IsoClass::G,
        IsoClass::H,
    ];

    /// 0 for A … 7 for H.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Geometric-mean Gd(n0) of the class, m³: 16e-6·4^i.
    pub fn gd0(self) -> f64 {
        16e-6 * 4f64.powi(self.index() as i32)
    }

    /// Lower and upper Gd(n0) limits of the class, m³ (A has no lower, H no upper limit in the
    /// standard; the values here are the geometric continuation, a factor 2 either side).
    pub fn limits(self) -> (f64, f64) {
        (self.gd0() / 2.0, self.gd0() * 2.0)
    }

    /// The class whose range contains `gd0` (m³); below A's range is A, above H's is H.
    pub fn from_gd0(gd0: f64) -> IsoClass {
        Self::ALL.into_iter().find(|class| gd0 < class.limits().1).unwrap_or(IsoClass::H)
    }

    pub fn letter(self) -> char {
        (b'A' + self.index() as u8) as char
    }
}

impl std::fmt::Display for IsoClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl std::str::FromStr for IsoClass {
    type Err = TerrainError;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let upper = text.trim().to_ascii_uppercase();
        Self::ALL.into_iter().find(|c| upper.len() == 1 && upper.starts_with(c.letter())).ok_or_else(|| {
            TerrainError::invalid("class", format!("'{text}' is not an ISO 8608 class (A to H)"))
        })
    }
}

/// How rough the profile is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Roughness {
    /// An ISO 8608 class: its geometric-mean Gd(n0) and w = 2.
    Class { class: IsoClass },
    /// A given spectrum.
    Spectrum {
        /// m³, Gd at n0 = 0.1 cycles/m.
        gd0: f64,
        /// waviness w (slope of log Gd over log n), dimensionless; ISO 8608 uses 2.
        waviness: f64,
    },
    /// A target RMS elevation by a named [`RmsDefinition`], spectrum shape `n^-w`. Each track is
    /// scaled so that its own measure equals `rms` exactly (a scale factor per track leaves the
    /// coherence between them unchanged).
    ///
    /// - [`RmsDefinition::Nrmm`]: the course is the ground an NRMM figure characterises, the
    ///   band its 1 ft survey and 10 ft high pass see: every spectral line is weighted by
    ///   [`crate::NrmmBand::course_amplitude`] (the measure's own high-pass response, nothing
    ///   above the 1 ft grid's Nyquist frequency), so the waves the measure would remove or
    ///   fold are not synthesised and the course's whole RMS is 1.07 to 1.09 times its NRMM
    ///   figure. Without the weighting an `n^-2` course scaled to an NRMM figure carries about
    ///   six times that RMS in waves longer than 3 m, ground far rougher than the ride course
    ///   the figure names.
    /// - [`RmsDefinition::Detrended`]: the shape over the whole synthesised band, long waves
    ///   included (the whole-course measure counts them).
    Rms {
        /// m.
        rms: f64,
        /// dimensionless.
        waviness: f64,
        /// Which RMS `rms` is.
        definition: RmsDefinition,
    },
}

impl Roughness {
    pub fn validate(&self) -> Result<(), TerrainError> {
        match *self {
            Roughness::Class { .. } => Ok(()),
            Roughness::Spectrum { gd0, waviness } => {
                require_positive("gd0", gd0)?;
                validate_waviness(waviness)
            }
            Roughness::Rms { rms, waviness, definition } => {
                require_positive("rms", rms)?;
                definition.validate()?;
                validate_waviness(waviness)
            }
        }
    }

    /// Gd(n0) (m³) and w of the spectrum before any RMS scaling.
    fn spectrum(&self) -> (f64, f64) {
        match *self {
            Roughness::Class { class } => (class.gd0(), 2.0),
            Roughness::Spectrum { gd0, waviness } => (gd0, waviness),
            Roughness::Rms { waviness, .. } => (1e-6, waviness),
        }
    }
}

fn validate_waviness(waviness: f64) -> Result<(), TerrainError> {
    if waviness.is_finite() && waviness > 0.0 && waviness <= 6.0 {
        Ok(())
    } else {
        Err(TerrainError::invalid("waviness", format!("must be in (0, 6], got {waviness}")))
    }
}

/// How the left and right tracks relate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackCorrelation {
    /// Coherence of an isotropic surface, depending on gauge and waviness ([`isotropic_coherency`]).
    #[default]
    Isotropic,
    /// Both tracks the same (pure heave and pitch, no roll input).
    Identical,
    /// Independent tracks (an upper bound on roll input).
    Independent,
}

/// Everything that defines a random profile apart from its grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RandomProfile {
    pub roughness: Roughness,
    /// cycles/m, lowest spatial frequency synthesised (default 0.01, wavelength 100 m).
    pub band_low: f64,
    /// cycles/m, highest spatial frequency synthesised (default 10, wavelength 0.1 m); capped at the
    /// grid's Nyquist frequency 1/(2·ds).
    pub band_high: f64,
    /// m, length of the raised-cosine ramp from flat ground into the random profile at the start.
    pub fade_in: f64,
    /// Seed of the ChaCha8 generator: the same seed gives the same profile bit for bit.
    pub seed: u64,
    pub correlation: TrackCorrelation,
}

impl RandomProfile {
    /// Defaults: band 0.01–10 cycles/m, 10 m fade-in, seed 0, isotropic coherence.
    pub fn new(roughness: Roughness) -> Self {
        Self {
            roughness,
            band_low: 0.01,
            band_high: 10.0,
            fade_in: 10.0,
            seed: 0,
            correlation: TrackCorrelation::Isotropic,
        }
    }

    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    pub fn validate(&self) -> Result<(), TerrainError> {
        self.roughness.validate()?;
        require_positive("band_low", self.band_low)?;
        require_positive("band_high", self.band_high)?;
        if self.band_high <= self.band_low {
            return Err(TerrainError::invalid(
                "band_high",
                format!("must exceed band_low ({} cycles/m), got {}", self.band_low, self.band_high),
            ));
        }
        require_non_negative("fade_in", self.fade_in)
    }

    /// Two tracks `gauge` m apart over [0, length] sampled every `ds` m.
    ///
    /// Memory is linear in `length`: one FFT of the smallest 2^a·3^b·5^c size ≥ the sample count
    /// (at most ~1.25× the samples), two spectrum buffers and the two output tracks.
    pub fn generate(&self, gauge: f64, length: f64, ds: f64) -> Result<Profile, TerrainError> {
        self.validate()?;
        require_positive("gauge", gauge)?;
        require_positive("length", length)?;
        require_positive("ds", ds)?;
        crate::profile::check_grid(length, ds)?;
        let samples = (length / ds).round() as usize + 1;
        if samples < 2 {
            return Err(TerrainError::invalid(
                "ds",
                format!("{ds} m leaves fewer than two samples over {length} m"),
            ));
        }
        let nyquist = 0.5 / ds;
        if self.band_low >= nyquist {
            return Err(TerrainError::invalid(
                "band_low",
                format!(
                    "{} cycles/m is above the grid's Nyquist frequency {nyquist} cycles/m",
                    self.band_low
                ),
            ));
        }
        let fft_len = smooth_size_at_least(samples.max(4));
        let dn = 1.0 / (fft_len as f64 * ds);
        let (gd0, waviness) = self.roughness.spectrum();
        let measured_band = match self.roughness {
            Roughness::Rms { definition: RmsDefinition::Nrmm(band), .. } => Some(band),
            _ => None,
        };
        let lines = fft_len / 2 + 1;
        // Lines 1..M/2-1 only: DC and Nyquist must be real for a real inverse FFT.
        let first = ((self.band_low / dn).ceil() as usize).max(1);
        let last = ((self.band_high / dn).floor() as usize).min(lines - 2);
        let coherency_argument = |k: usize| 2.0 * std::f64::consts::PI * (k as f64 * dn) * gauge;
        let coherency = CoherencyTable::new(
            waviness,
            match self.correlation {
                TrackCorrelation::Isotropic => Some((coherency_argument(first), coherency_argument(last))),
                TrackCorrelation::Identical | TrackCorrelation::Independent => None,
            },
        );

        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut left = vec![Complex::new(0.0, 0.0); lines];
        let mut right = vec![Complex::new(0.0, 0.0); lines];
        for k in first..=last {
            let n = k as f64 * dn;
            // Inverse real FFT sums X_k·e^{iθ} + conj: a cosine of amplitude 2|X_k|.
            let shape = if waviness == 2.0 { (N0 / n) * (N0 / n) } else { (n / N0).powf(-waviness) };
            let weight = measured_band.map_or(1.0, |band| band.course_amplitude(n));
            let half_amplitude = 0.5 * (2.0 * gd0 * shape * dn).sqrt() * weight;
            let x1 = unit_phasor(&mut rng) * half_amplitude;
            left[k] = x1;
            right[k] = match self.correlation {
                TrackCorrelation::Identical => x1,
                TrackCorrelation::Independent => unit_phasor(&mut rng) * half_amplitude,
                TrackCorrelation::Isotropic => {
                    let gamma = coherency.at(coherency_argument(k));
                    let x2 = unit_phasor(&mut rng) * half_amplitude;
                    x1 * gamma + x2 * (1.0 - gamma * gamma).max(0.0).sqrt()
                }
            };
        }

        let mut planner = RealFftPlanner::<f64>::new();
        let inverse = planner.plan_fft_inverse(fft_len);
        let mut output = inverse.make_output_vec();
        let mut scratch = inverse.make_scratch_vec();
        let mut tracks = Vec::with_capacity(2);
        for spectrum in [&mut left, &mut right] {
            inverse
                .process_with_scratch(spectrum, &mut output, &mut scratch)
                .expect("DC and Nyquist are real and the buffers come from the plan");
            let mut z = output[..samples].to_vec();
            apply_fade_in(&mut z, ds, self.fade_in);
            tracks.push(z);
        }
        let right_z = tracks.pop().expect("two tracks");
        let left_z = tracks.pop().expect("two tracks");
        let (mut left, mut right) = (TrackProfile::new(0.0, ds, left_z), TrackProfile::new(0.0, ds, right_z));
        if let Roughness::Rms { rms, definition, .. } = self.roughness {
            // every definition here is linear in the elevations, so one scale factor hits it
            for track in [&mut left, &mut right] {
                let current = definition.measure(track).ok_or_else(|| {
                    TerrainError::invalid(
                        "length",
                        format!("{length} m is too short to measure the {} RMS", definition.name()),
                    )
                })?;
                if current > 0.0 {
                    let scale = rms / current;
                    *track = TrackProfile::new(0.0, ds, track.samples().iter().map(|z| z * scale).collect());
                }
            }
        }
        Ok(Profile { gauge, left, right })
    }
}

/// A uniformly distributed point on the unit circle, by rejection from the square (no
/// trigonometry, so the phases are the same bits on every platform).
fn unit_phasor(rng: &mut ChaCha8Rng) -> Complex<f64> {
    loop {
        let u = 2.0 * rng.random::<f64>() - 1.0;
        let v = 2.0 * rng.random::<f64>() - 1.0;
        let r2 = u * u + v * v;
        if r2 <= 1.0 && r2 > 1e-12 {
            let r = r2.sqrt();
            return Complex::new(u / r, v / r);
        }
    }
}

fn apply_fade_in(z: &mut [f64], ds: f64, fade_in: f64) {
    if fade_in <= 0.0 {
        return;
    }
    for (i, value) in z.iter_mut().enumerate() {
        let s = i as f64 * ds;
        if s >= fade_in {
            break;
        }
        *value *= 0.5 * (1.0 - (std::f64::consts::PI * s / fade_in).cos());
    }
}

/// Smallest 2^a·3^b·5^c ≥ n (an FFT size rustfft handles fast).
fn smooth_size_at_least(n: usize) -> usize {
    let mut best = n.next_power_of_two();
    let mut p5 = 1usize;
    while p5 < best {
        let mut p35 = p5;
        while p35 < best {
            let mut size = p35;
            while size < n {
                size *= 2;
            }
            best = best.min(size);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best
}

/// Variance about the least-squares line of evenly spaced samples (m²).
pub fn detrended_variance(z: &[f64]) -> f64 {
    let n = z.len() as f64;
    if z.len() < 3 {
        return 0.0;
    }
    let mean_i = (n - 1.0) / 2.0;
    let mean_z = z.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in z.iter().enumerate() {
        let di = i as f64 - mean_i;
        sxy += di * (v - mean_z);
        sxx += di * di;
    }
    let slope = sxy / sxx;
    z.iter()
        .enumerate()
        .map(|(i, v)| {
            let r = v - mean_z - slope * (i as f64 - mean_i);
            r * r
        })
        .sum::<f64>()
        / n
}

/// Coherency γ(n) (real, in [0, 1]) between two parallel lines `gauge` m apart on an isotropic
/// random surface whose profiles along each line have the PSD `∝ n^-w`; the magnitude-squared
/// coherence is γ².
///
/// An isotropic surface (Dodds & Robson 1973) has a 2-D spectrum `S(κ) ∝ κ^-(w+1)`; integrating
/// it over the lateral wavenumber with and without the phase factor of the lateral offset B gives
/// `γ(n) = 2^(1-ν)/Γ(ν) · x^ν·K_ν(x)`, `ν = w/2`, `x = 2π·n·B`, with `K_ν` the modified Bessel
/// function of the second kind. For w = 2: `γ = x·K₁(x)`. γ → 1 at long wavelengths and decays
/// like `e^-x` once the wavelength is shorter than about 2π·B.
pub fn isotropic_coherency(n: f64, gauge: f64, waviness: f64) -> f64 {
    matern(2.0 * std::f64::consts::PI * n.abs() * gauge, 0.5 * waviness)
}

/// `2^(1-ν)/Γ(ν)·x^ν·K_ν(x)`, 1 at x = 0.
fn matern(x: f64, nu: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    if x > 700.0 {
        return 0.0;
    }
    // ln of the prefactor and x^ν, then K_ν(x)·e^x (scaled so that large x does not underflow).
    let log_scale = (1.0 - nu) * std::f64::consts::LN_2 - ln_gamma(nu) + nu * x.ln() - x;
    (log_scale.exp() * bessel_k_scaled(nu, x)).clamp(0.0, 1.0)
}

/// `e^x·K_ν(x)` for x > 0 from `K_ν(x) = ∫₀^∞ e^{-x·cosh t}·cosh(ν t) dt`. The integrand is even
/// and analytic and decays doubly exponentially, so the trapezoid rule converges geometrically:
/// it is analytic in the strip |Im t| < π/2, where its error is of order e^{-π²/h} (Trefethen &
/// Weideman 2014, "The exponentially convergent trapezoidal rule"), below 10⁻⁴² at h = 0.1.
fn bessel_k_scaled(nu: f64, x: f64) -> f64 {
    let h: f64 = 0.1;
    let mut sum = 0.5; // t = 0: e^{-x(cosh 0 - 1)}·cosh 0 = 1, half weight
    let mut t = h;
    loop {
        let term = (-x * (t.cosh() - 1.0) + nu * t).exp() * 0.5 * (1.0 + (-2.0 * nu * t).exp());
        sum += term;
        if term < 1e-17 * sum || t > 60.0 {
            break;
        }
        t += h;
    }
    sum * h
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; ~1e-15 relative).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x)Γ(1-x) = π / sin(πx).
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// γ(x) tabulated on a logarithmic grid of x = 2π·n·B, so synthesis does not evaluate a Bessel
/// integral per spectral line. Linear in ln x with 200 points per decade: error < 1e-5. The grid's
/// nodes are computed up front only where the synthesis will look (the small arguments, which the
/// Bessel integral takes longest over, lie below a course's band); any other node is computed when
/// asked for, to the same value, so a look-up does not depend on which nodes were computed first.
struct CoherencyTable {
    nu: f64,
    /// Index of the first node computed up front.
    first: usize,
    values: Vec<f64>,
}

const TABLE_LOG10_MIN: f64 = -5.0;
const TABLE_LOG10_MAX: f64 = 2.0;
const TABLE_PER_DECADE: f64 = 200.0;
/// Nodes of the grid, from 10^TABLE_LOG10_MIN to 10^TABLE_LOG10_MAX.
const TABLE_NODES: usize = ((TABLE_LOG10_MAX - TABLE_LOG10_MIN) * TABLE_PER_DECADE) as usize + 1;

impl CoherencyTable {
    /// The table for `waviness`, its nodes for arguments in `looked_up` (x from, x to) computed up
    /// front (none without it).
    fn new(waviness: f64, looked_up: Option<(f64, f64)>) -> Self {
        let nu = 0.5 * waviness;
        let (first, end) = match looked_up {
            Some((from, to)) => {
                let node = |x: f64| (Self::position(x).max(0.0) as usize).min(TABLE_NODES);
                (node(from), (node(to) + 2).min(TABLE_NODES))
            }
            None => (0, 0),
        };
        let values = (first..end.max(first)).map(|i| Self::node_value(i, nu)).collect();
        Self { nu, first, values }
    }

    /// x's place on the grid, in nodes from the first.
    fn position(x: f64) -> f64 {
        (x.log10() - TABLE_LOG10_MIN) * TABLE_PER_DECADE
    }

    fn node_value(i: usize, nu: f64) -> f64 {
        matern(10f64.powf(TABLE_LOG10_MIN + i as f64 / TABLE_PER_DECADE), nu)
    }

    fn node(&self, i: usize) -> f64 {
        match i.checked_sub(self.first).and_then(|k| self.values.get(k)) {
            Some(&value) => value,
            None => Self::node_value(i, self.nu),
        }
    }

    fn at(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return 1.0;
        }
        let position = Self::position(x);
        if position <= 0.0 {
            return matern(x, self.nu);
        }
        let i = position as usize;
        if i + 1 >= TABLE_NODES {
            // x > 100: γ < x^ν·e^-x < 1e-38, zero to double precision for coherence purposes.
            return 0.0;
        }
        let f = position - i as f64;
        let (here, next) = (self.node(i), self.node(i + 1));
        here + (next - here) * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_values_follow_the_standard_table() {
        // ISO 8608 Table: geometric means 16, 64, 256, 1024, ... ×1e-6 m³; class B spans 32–128.
        assert!((IsoClass::A.gd0() - 16e-6).abs() < 1e-18);
        assert!((IsoClass::D.gd0() - 1024e-6).abs() < 1e-15);
        assert!((IsoClass::H.gd0() - 262_144e-6).abs() < 1e-12);
        assert_eq!(IsoClass::B.limits(), (32e-6, 128e-6));
        assert_eq!(IsoClass::from_gd0(31e-6), IsoClass::A);
        assert_eq!(IsoClass::from_gd0(33e-6), IsoClass::B);
        assert_eq!(IsoClass::from_gd0(1e-9), IsoClass::A);
        assert_eq!(IsoClass::from_gd0(1.0), IsoClass::H);
        assert_eq!("d".parse::<IsoClass>().unwrap(), IsoClass::D);
        assert!("I".parse::<IsoClass>().unwrap_err().to_string().starts_with("class:"));
    }

    #[test]
    fn ln_gamma_matches_known_values() {
        // Γ(1) = 1, Γ(1/2) = √π, Γ(5) = 24, Γ(1.5) = √π/2.
        assert!(ln_gamma(1.0).abs() < 1e-14);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(1.5) - (std::f64::consts::PI.sqrt() / 2.0).ln()).abs() < 1e-13);
    }

    #[test]
    fn half_integer_matern_has_its_closed_form() {
        // ν = 1/2: K_{1/2}(x) = sqrt(π/(2x))·e^-x, so γ = e^-x exactly; ν = 3/2: (1 + x)·e^-x.
        for &x in &[1e-3, 0.1, 1.0, 3.0, 10.0, 30.0] {
            assert!((matern(x, 0.5) - (-x).exp()).abs() < 1e-14, "x = {x}");
            assert!((matern(x, 1.5) - (1.0 + x) * (-x).exp()).abs() < 1e-14, "x = {x}");
        }
    }

    #[test]
    fn table_interpolation_matches_direct_evaluation() {
        let table = CoherencyTable::new(2.0, Some((1e-4, 1e2)));
        for i in 0..500 {
            let x = 10f64.powf(-4.0 + 6.0 * i as f64 / 500.0);
            assert!((table.at(x) - matern(x, 1.0)).abs() < 1e-5, "x = {x}");
        }
    }

    /// The nodes computed up front decide nothing: a table with only a narrow band of them, or
    /// none, gives every look-up's bits as one with all of them.
    #[test]
    fn a_tables_look_ups_do_not_depend_on_its_nodes_computed_up_front() {
        let full = CoherencyTable::new(3.0, Some((1e-5, 1e2)));
        assert_eq!(full.values.len(), TABLE_NODES);
        for looked_up in [Some((0.3, 2.0)), Some((50.0, 1e3)), None] {
            let part = CoherencyTable::new(3.0, looked_up);
            for i in 0..700 {
                let x = 10f64.powf(-5.5 + 8.0 * i as f64 / 700.0);
                assert_eq!(part.at(x).to_bits(), full.at(x).to_bits(), "x = {x}, {looked_up:?}");
            }
        }
    }

    #[test]
    fn smooth_sizes_are_small_and_smooth() {
        assert_eq!(smooth_size_at_least(2_000_001), 2_025_000); // 2³·3⁴·5⁵, 1.2 % padding
        assert_eq!(smooth_size_at_least(1000), 1000);
        assert_eq!(smooth_size_at_least(1001), 1024);
        for n in [5usize, 17, 1_234_567] {
            let mut m = smooth_size_at_least(n);
            assert!(m >= n && m < n + n / 4 + 2);
            for p in [2, 3, 5] {
                while m % p == 0 {
                    m /= p;
                }
            }
            assert_eq!(m, 1);
        }
    }

    #[test]
    fn errors_name_the_parameter() {
        let bad =
            RandomProfile { band_high: 0.001, ..RandomProfile::new(Roughness::Class { class: IsoClass::C }) };
        assert!(bad.validate().unwrap_err().to_string().starts_with("band_high:"));
        let bad = RandomProfile::new(Roughness::Spectrum { gd0: -1.0, waviness: 2.0 });
        assert!(bad.validate().unwrap_err().to_string().starts_with("gd0:"));
        let ok = RandomProfile::new(Roughness::Class { class: IsoClass::C });
        assert!(ok.generate(2.0, 10.0, 0.0).unwrap_err().to_string().starts_with("ds:"));
    }
}
