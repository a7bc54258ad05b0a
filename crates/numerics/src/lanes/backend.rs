//! The instruction sets lane work runs on: [`LaneBackend`] picks one at run time (AVX where the
//! processor has it, SSE2 on any other x86-64, plain arrays elsewhere, all with the same bits), and
//! [`LaneWork`] is work written once over all of them. [`run_avx`] is the one place compiled for
//! AVX: everything the work calls must be `#[inline(always)]` generic code to be compiled with it.

#[cfg(target_arch = "x86_64")]
use super::{Avx, Avx4, Sse2x2};
use super::{F64x4, Lanes, LANES};

/// A [`super`] backend: same bits on each.
#[derive(Debug, Clone, Copy)]
pub enum LaneBackend {
    #[cfg_attr(target_arch = "x86_64", allow(dead_code))]
    Portable,
    #[cfg(target_arch = "x86_64")]
    Sse2,
    #[cfg(target_arch = "x86_64")]
    Avx(Avx),
}

/// Work written once over the lane backends ([`LaneBackend::run`] picks one).
pub trait LaneWork {
    type Output;
    fn run<V: Lanes>(self, token: V::Token) -> Self::Output;
}

impl LaneBackend {
    /// `work` on this backend's instructions.
    #[inline]
    pub fn run<W: LaneWork>(self, work: W) -> W::Output {
        match self {
            LaneBackend::Portable => work.run::<F64x4>(()),
            #[cfg(target_arch = "x86_64")]
            LaneBackend::Sse2 => work.run::<Sse2x2>(()),
            // SAFETY: the token shows the processor has AVX
            #[cfg(target_arch = "x86_64")]
            LaneBackend::Avx(token) => unsafe { run_avx(token, work) },
        }
    }

    /// The widest this processor runs.
    pub fn fastest() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            Avx::detect().map_or(LaneBackend::Sse2, LaneBackend::Avx)
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            LaneBackend::Portable
        }
    }

    /// Every backend this processor runs, the portable one first.
    pub fn all() -> Vec<Self> {
        let mut all = vec![LaneBackend::Portable];
        #[cfg(target_arch = "x86_64")]
        {
            all.push(LaneBackend::Sse2);
            all.extend(Avx::detect().map(LaneBackend::Avx));
        }
        all
    }
}

/// `work` compiled for AVX: four lanes to an instruction, the same operations as on the other
/// backends and so the same bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn run_avx<W: LaneWork>(token: Avx, work: W) -> W::Output {
    work.run::<Avx4>(token)
}

/// The lane of the first highest of four running maxima, each lane's `highest` value at index
/// `at` (negative where the lane found none): the highest value, and of equal ones the lowest
/// index, so what one scan keeping the first strictly higher value finds over all the lanes'
/// indices. None where no lane found one.
pub fn first_highest_lane(highest: [f64; LANES], at: [f64; LANES]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for lane in (0..LANES).filter(|&lane| at[lane] >= 0.0) {
        best = match best {
            Some(kept)
                if highest[kept] > highest[lane]
                    || (highest[kept] == highest[lane] && at[kept] < at[lane]) =>
            {
                Some(kept)
            }
            _ => Some(lane),
        };
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The highest wins, the lowest index among equals, lanes without one are passed over.
    #[test]
    fn the_first_highest_lane_is_the_highest_with_the_lowest_index() {
        assert_eq!(first_highest_lane([1.0, 3.0, 3.0, 2.0], [0.0, 5.0, 1.0, 3.0]), Some(2));
        assert_eq!(first_highest_lane([1.0, 3.0, 9.0, 2.0], [0.0, 5.0, -1.0, 3.0]), Some(1));
        assert_eq!(first_highest_lane([0.0; 4], [-1.0; 4]), None);
        assert_eq!(first_highest_lane([-1.0, -1.0, -1.0, -1.0], [7.0, 6.0, 5.0, 4.0]), Some(3));
    }
}
