//! The control spline a sampling planner searches over: `P` knots spread
//! evenly over the horizon, linearly interpolated, held after the last.

/// Knot times and values (row-major: knot × control).
#[derive(Clone, Debug, PartialEq)]
pub struct Spline {
    /// Time of the first knot (s).
    pub start: f64,
    /// Time between knots (s).
    pub spacing: f64,
    /// Number of controls.
    pub nu: usize,
    /// `knots × nu` values.
    pub values: Vec<f64>,
}

impl Spline {
    /// A spline holding `u` at every one of `knots` knots.
    pub fn constant(start: f64, spacing: f64, knots: usize, u: &[f64]) -> Spline {
        Spline {
            start,
            spacing,
            nu: u.len(),
            values: u.iter().copied().cycle().take(knots * u.len()).collect(),
        }
    }

    /// Number of knots.
    pub fn knots(&self) -> usize {
        self.values.len() / self.nu.max(1)
    }

    /// The controls at time `t` into `out`.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let n = self.knots();
        let s = ((t - self.start) / self.spacing).max(0.0);
        let k = (s.floor() as usize).min(n - 1);
        if k + 1 >= n {
            out.copy_from_slice(&self.values[(n - 1) * self.nu..n * self.nu]);
            return;
        }
        let a = s - k as f64;
        let (lo, hi) = (
            &self.values[k * self.nu..],
            &self.values[(k + 1) * self.nu..],
        );
        for (i, o) in out.iter_mut().enumerate() {
            *o = lo[i] + a * (hi[i] - lo[i]);
        }
    }

    /// This spline re-sampled onto knots starting at `start`, so the plan
    /// carries over as time moves on.
    pub fn shifted(&self, start: f64) -> Spline {
        let mut values = vec![0.0; self.values.len()];
        for k in 0..self.knots() {
            let t = start + k as f64 * self.spacing;
            self.eval(t, &mut values[k * self.nu..(k + 1) * self.nu]);
        }
        Spline {
            start,
            spacing: self.spacing,
            nu: self.nu,
            values,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_holds_and_shifts() {
        let s = Spline {
            start: 1.0,
            spacing: 0.5,
            nu: 1,
            values: vec![0.0, 1.0, 3.0],
        };
        let mut u = [0.0];
        s.eval(1.25, &mut u);
        assert!((u[0] - 0.5).abs() < 1e-12);
        s.eval(0.0, &mut u);
        assert_eq!(u[0], 0.0);
        s.eval(9.0, &mut u);
        assert_eq!(u[0], 3.0);
        let t = s.shifted(1.5);
        assert_eq!(t.values, vec![1.0, 3.0, 3.0]);
    }
}
