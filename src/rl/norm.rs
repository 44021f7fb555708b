//! Running observation normalisation, as stable-baselines3's
//! `VecNormalize` (parallel mean/variance update, clip at ±10).

use serde::{Deserialize, Serialize};

/// Running mean and variance of each input component.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunningNorm {
    mean: Vec<f64>,
    var: Vec<f64>,
    count: f64,
}

/// Normalised inputs are clipped to ±this.
const CLIP: f32 = 10.0;

impl RunningNorm {
    /// No data yet (mean 0, variance 1).
    pub fn new(dim: usize) -> Self {
        RunningNorm {
            mean: vec![0.0; dim],
            var: vec![1.0; dim],
            count: 1e-4,
        }
    }

    /// Fold in one sample.
    pub fn update(&mut self, x: &[f32]) {
        let total = self.count + 1.0;
        for ((m, v), &x) in self.mean.iter_mut().zip(&mut self.var).zip(x) {
            let delta = f64::from(x) - *m;
            let new_mean = *m + delta / total;
            let m2 = *v * self.count + delta * delta * self.count / total;
            *m = new_mean;
            *v = m2 / total;
        }
        self.count = total;
    }

    /// Normalise rows of width `dim` in place.
    pub fn apply(&self, rows: &mut [f32]) {
        let dim = self.mean.len();
        for row in rows.chunks_exact_mut(dim) {
            for ((x, m), v) in row.iter_mut().zip(&self.mean).zip(&self.var) {
                let z = (f64::from(*x) - m) / (v + 1e-8).sqrt();
                *x = (z as f32).clamp(-CLIP, CLIP);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_sample_mean_and_variance() {
        let mut n = RunningNorm::new(1);
        let xs = [1.0_f32, 2.0, 3.0, 4.0, 10.0];
        for x in xs {
            n.update(&[x]);
        }
        assert!((n.mean[0] - 4.0).abs() < 1e-3);
        assert!((n.var[0] - 10.0).abs() < 1e-2);
        let mut row = [4.0_f32];
        n.apply(&mut row);
        assert!(row[0].abs() < 1e-3);
    }
}
