//! A xorshift stream of uniform numbers in [-1, 1), shared by tests and
//! benches (included with `#[path]`): random actions without a dependency,
//! and a stream no crate update can change under a test.

/// xorshift64 state; seed it with any non-zero value.
pub struct Noise(pub u64);

impl Noise {
    /// The next number in [-1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}
