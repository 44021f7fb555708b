//! Seeded random helpers shared by the planner and the learner.

use rand::Rng;

/// A standard normal sample (Box–Muller; rand's distributions crate would
/// be a dependency for two lines).
pub(crate) fn gaussian(rng: &mut impl Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
