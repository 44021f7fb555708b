//! Multilayer perceptrons with hand-written backpropagation.
//!
//! Why not `candle-nn`: a checkpoint must resume a run exactly, which
//! needs the optimiser's moment estimates, and candle-nn's `AdamW` keeps
//! them private. TD3's networks are three dense layers, so the whole
//! network is a flat `Vec<f32>` here (trivially serialised, averaged and
//! optimised), and the GEMMs go to `matrixmultiply`, which has AVX2 and
//! AVX-512 kernels. Every output element is computed by one fixed loop,
//! so results do not depend on thread scheduling.

use rand::Rng;
use serde::{Deserialize, Serialize};

/// What the last layer applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Output {
    /// Nothing (critics).
    Linear,
    /// `tanh` (actors: actions in [−1, 1]).
    Tanh,
}

/// A ReLU network: `sizes[0]` inputs, hidden layers, `sizes.last()` outputs.
///
/// ```
/// use lingo::rl::nn::{Mlp, Output, Tape};
/// use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
/// let net = Mlp::new(&[3, 16, 2], Output::Tanh, &mut rng);
/// let mut tape = Tape::default();
/// let y = net.forward(&[0.1, 0.2, 0.3, -0.1, -0.2, -0.3], 2, &mut tape);
/// assert_eq!(y.len(), 4);
/// assert!(y.iter().all(|v| v.abs() <= 1.0));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    sizes: Vec<usize>,
    output: Output,
    /// Layer by layer: the weights (`in × out`, row-major) then the biases.
    params: Vec<f32>,
}

/// The activations of one forward pass, kept for the backward pass.
#[derive(Clone, Debug, Default)]
pub struct Tape {
    batch: usize,
    /// `acts[0]` is the input; `acts[l + 1]` the output of layer `l`.
    acts: Vec<Vec<f32>>,
    /// Scratch for the backward pass.
    delta: Vec<f32>,
    delta_next: Vec<f32>,
}

impl Mlp {
    /// Initialised as PyTorch's `nn.Linear`: weights and biases uniform in
    /// ±1/√fan_in.
    pub fn new(sizes: &[usize], output: Output, rng: &mut impl Rng) -> Mlp {
        assert!(sizes.len() >= 2, "an MLP needs an input and an output size");
        let mut params = Vec::new();
        for w in sizes.windows(2) {
            let bound = 1.0 / (w[0] as f32).sqrt();
            for _ in 0..w[0] * w[1] + w[1] {
                params.push(rng.random_range(-bound..bound));
            }
        }
        Mlp {
            sizes: sizes.to_vec(),
            output,
            params,
        }
    }

    /// Input width.
    pub fn input_dim(&self) -> usize {
        self.sizes[0]
    }

    /// Output width.
    pub fn output_dim(&self) -> usize {
        *self.sizes.last().expect("at least two sizes")
    }

    /// Layer sizes, input first.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// All parameters, flat.
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// All parameters, flat and mutable (the optimiser's view).
    pub fn params_mut(&mut self) -> &mut [f32] {
        &mut self.params
    }

    /// Multiply-adds of a forward pass per sample.
    pub fn macs_per_sample(&self) -> usize {
        self.sizes.windows(2).map(|w| w[0] * w[1]).sum()
    }

    /// Set the output layer's weights and biases to zero, so the network
    /// outputs exactly 0 (a residual policy that starts as its base).
    /// The output layer still gets gradients; the layers below get them
    /// once its weights move.
    pub fn zero_output_layer(&mut self) {
        let n = self.sizes.len();
        let (n_in, n_out) = (self.sizes[n - 2], self.sizes[n - 1]);
        let len = self.params.len();
        self.params[len - (n_in * n_out + n_out)..].fill(0.0);
    }

    /// `target ← τ·self + (1 − τ)·target` (Polyak averaging).
    pub fn polyak_into(&self, target: &mut Mlp, tau: f32) {
        for (t, s) in target.params.iter_mut().zip(&self.params) {
            *t += tau * (s - *t);
        }
    }

    /// Forward `batch` row-major inputs; returns the `batch × out` outputs
    /// (borrowed from `tape`).
    pub fn forward<'t>(&self, x: &[f32], batch: usize, tape: &'t mut Tape) -> &'t [f32] {
        assert_eq!(x.len(), batch * self.input_dim(), "input shape");
        let layers = self.sizes.len() - 1;
        tape.batch = batch;
        tape.acts.resize_with(layers + 1, Vec::new);
        tape.acts[0].clear();
        tape.acts[0].extend_from_slice(x);
        let mut at = 0;
        for l in 0..layers {
            let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
            let w = &self.params[at..at + n_in * n_out];
            let b = &self.params[at + n_in * n_out..at + n_in * n_out + n_out];
            at += n_in * n_out + n_out;
            let (before, after) = tape.acts.split_at_mut(l + 1);
            let y = &mut after[0];
            y.resize(batch * n_out, 0.0);
            for row in y.chunks_exact_mut(n_out) {
                row.copy_from_slice(b);
            }
            gemm(batch, n_in, n_out, &before[l], false, w, false, y, 1.0);
            if l + 1 < layers {
                y.iter_mut().for_each(|v| *v = v.max(0.0));
            } else if self.output == Output::Tanh {
                y.iter_mut().for_each(|v| *v = v.tanh());
            }
        }
        &tape.acts[layers]
    }

    /// Backpropagate `dy` (∂loss/∂output, `batch × out`) through the pass
    /// recorded in `tape`. Adds ∂loss/∂params into `grads` when given, and
    /// writes ∂loss/∂input into `dx` when given.
    pub fn backward(
        &self,
        tape: &mut Tape,
        dy: &[f32],
        mut grads: Option<&mut [f32]>,
        dx: Option<&mut Vec<f32>>,
    ) {
        let layers = self.sizes.len() - 1;
        let batch = tape.batch;
        assert_eq!(dy.len(), batch * self.output_dim(), "output gradient shape");
        if let Some(g) = grads.as_deref() {
            assert_eq!(g.len(), self.params.len(), "gradient buffer shape");
        }
        let mut delta = std::mem::take(&mut tape.delta);
        let mut next = std::mem::take(&mut tape.delta_next);
        delta.clear();
        delta.extend_from_slice(dy);
        let offsets = self.offsets();
        for l in (0..layers).rev() {
            let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
            let y = &tape.acts[l + 1];
            if l + 1 < layers {
                // A select, not a branch, so the loop vectorises.
                for (d, &v) in delta.iter_mut().zip(y) {
                    *d = if v > 0.0 { *d } else { 0.0 };
                }
            } else if self.output == Output::Tanh {
                for (d, &v) in delta.iter_mut().zip(y) {
                    *d *= 1.0 - v * v;
                }
            }
            let at = offsets[l];
            if let Some(g) = grads.as_deref_mut() {
                let (gw, gb) = g[at..at + n_in * n_out + n_out].split_at_mut(n_in * n_out);
                // dW = Xᵀ δ
                gemm(
                    n_in,
                    batch,
                    n_out,
                    &tape.acts[l],
                    true,
                    &delta,
                    false,
                    gw,
                    1.0,
                );
                for row in delta.chunks_exact(n_out) {
                    for (b, d) in gb.iter_mut().zip(row) {
                        *b += d;
                    }
                }
            }
            if l > 0 || dx.is_some() {
                let w = &self.params[at..at + n_in * n_out];
                next.clear();
                next.resize(batch * n_in, 0.0);
                // dX = δ Wᵀ
                gemm(batch, n_out, n_in, &delta, false, w, true, &mut next, 0.0);
                std::mem::swap(&mut delta, &mut next);
            }
        }
        if let Some(dx) = dx {
            dx.clear();
            dx.extend_from_slice(&delta);
        }
        tape.delta = delta;
        tape.delta_next = next;
    }

    fn offsets(&self) -> Vec<usize> {
        let mut at = 0;
        self.sizes
            .windows(2)
            .map(|w| {
                let o = at;
                at += w[0] * w[1] + w[1];
                o
            })
            .collect()
    }
}

/// `c ← a·b + beta·c` for row-major `a` (`m × k`, or `k × m` when
/// `a_t`), `b` (`k × n`, or `n × k` when `b_t`) and `c` (`m × n`).
#[allow(clippy::too_many_arguments)]
pub fn gemm(
    m: usize,
    k: usize,
    n: usize,
    a: &[f32],
    a_t: bool,
    b: &[f32],
    b_t: bool,
    c: &mut [f32],
    beta: f32,
) {
    assert!(
        a.len() >= m * k && b.len() >= k * n && c.len() >= m * n,
        "gemm shapes"
    );
    let (rsa, csa) = if a_t {
        (1, m as isize)
    } else {
        (k as isize, 1)
    };
    let (rsb, csb) = if b_t {
        (1, k as isize)
    } else {
        (n as isize, 1)
    };
    // SAFETY: the assertion above bounds every index the strides reach:
    // row-major a (m×k or its transpose), b (k×n or its transpose), c (m×n).
    unsafe {
        matrixmultiply::sgemm(
            m,
            k,
            n,
            1.0,
            a.as_ptr(),
            rsa,
            csa,
            b.as_ptr(),
            rsb,
            csb,
            beta,
            c.as_mut_ptr(),
            n as isize,
            1,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn loss(net: &Mlp, x: &[f32], batch: usize) -> f32 {
        let mut tape = Tape::default();
        net.forward(x, batch, &mut tape)
            .iter()
            .enumerate()
            .map(|(i, y)| y * (i as f32 * 0.3 - 0.5))
            .sum()
    }

    /// Backpropagation against central differences, for parameters and
    /// inputs, for both output kinds.
    #[test]
    fn gradients_match_finite_differences() {
        for output in [Output::Linear, Output::Tanh] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            let net = Mlp::new(&[4, 7, 5, 2], output, &mut rng);
            let batch = 3;
            let x: Vec<f32> = (0..batch * 4).map(|i| (i as f32 * 0.37).sin()).collect();
            let mut tape = Tape::default();
            let n_out = net.forward(&x, batch, &mut tape).len();
            let dy: Vec<f32> = (0..n_out).map(|i| i as f32 * 0.3 - 0.5).collect();
            let mut grads = vec![0.0; net.params().len()];
            let mut dx = Vec::new();
            net.backward(&mut tape, &dy, Some(&mut grads), Some(&mut dx));
            let h = 1e-2;
            for i in (0..grads.len()).step_by(5) {
                let (mut up, mut down) = (net.clone(), net.clone());
                up.params_mut()[i] += h;
                down.params_mut()[i] -= h;
                let fd = (loss(&up, &x, batch) - loss(&down, &x, batch)) / (2.0 * h);
                assert!(
                    (fd - grads[i]).abs() < 2e-2,
                    "param {i}: {fd} vs {}",
                    grads[i]
                );
            }
            for i in 0..x.len() {
                let (mut up, mut down) = (x.clone(), x.clone());
                up[i] += h;
                down[i] -= h;
                let fd = (loss(&net, &up, batch) - loss(&net, &down, batch)) / (2.0 * h);
                assert!((fd - dx[i]).abs() < 2e-2, "input {i}: {fd} vs {}", dx[i]);
            }
        }
    }

    #[test]
    fn gemm_transposes() {
        // a = [[1,2],[3,4]], b = [[5,6],[7,8]]
        let (a, b) = ([1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]);
        let mut c = [0.0; 4];
        gemm(2, 2, 2, &a, false, &b, false, &mut c, 0.0);
        assert_eq!(c, [19.0, 22.0, 43.0, 50.0]);
        gemm(2, 2, 2, &a, true, &b, false, &mut c, 0.0);
        assert_eq!(c, [26.0, 30.0, 38.0, 44.0]);
        gemm(2, 2, 2, &a, false, &b, true, &mut c, 0.0);
        assert_eq!(c, [17.0, 23.0, 39.0, 53.0]);
    }
}
