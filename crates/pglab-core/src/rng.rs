//! The project's one generator and the draws built on it.
//!
//! ChaCha8 is specified bit for bit, so a seed gives the same stream natively and in wasm,
//! today and after upgrades. Floats are made here, not by a library, for the same reason.

use rand_core::{RngCore, SeedableRng};

/// The project's generator.
pub type Generator = rand_chacha::ChaCha8Rng;

/// A generator from a user-visible seed.
pub fn generator(seed: u64) -> Generator {
    Generator::seed_from_u64(seed)
}

/// A uniform draw in [0, 1) with 53 random bits.
pub fn uniform01(rng: &mut impl RngCore) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal draw (Box-Muller, with `libm` so every target agrees).
pub(crate) fn standard_normal(rng: &mut impl RngCore) -> f64 {
    // 1 - u lies in (0, 1], so the log is finite.
    let u1 = 1.0 - uniform01(rng);
    let u2 = uniform01(rng);
    libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2)
}

/// theta ~ N(0, 1) entrywise, `len` entries.
pub fn normal_theta(len: usize, seed: u64) -> Vec<f64> {
    let mut rng = generator(seed);
    (0..len).map(|_| standard_normal(&mut rng)).collect()
}
