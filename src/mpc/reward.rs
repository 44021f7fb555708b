//! A reward as MuJoCo MPC and L2R write it: `r = −Σᵢ wᵢ · nᵢ(rᵢ(x))`, one
//! named term per residual, each a closure over the simulation state. No
//! interpretation happens on the hot path: the program ran once, and what
//! is left is a vector of closures with their weights.

use super::Data;

/// A residual's norm, squared: the closure returns `‖r‖²` (quadratic
/// norm, as L2R's terms use).
pub type Residual = Box<dyn Fn(&Data) -> f64 + Send + Sync>;

/// One weighted term.
pub struct Term {
    /// The term's name, as traces and plots show it.
    pub name: String,
    /// Its weight (non-negative).
    pub weight: f64,
    /// `‖r(x)‖²`.
    pub residual: Residual,
}

impl std::fmt::Debug for Term {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Term")
            .field("name", &self.name)
            .field("weight", &self.weight)
            .finish_non_exhaustive()
    }
}

/// The reward of one plan: its terms.
#[derive(Debug, Default)]
pub struct Reward {
    terms: Vec<Term>,
}

impl Reward {
    /// A reward from its terms; terms of zero weight are dropped, since
    /// they cannot change a plan.
    pub fn new(terms: Vec<Term>) -> Reward {
        Reward {
            terms: terms.into_iter().filter(|t| t.weight > 0.0).collect(),
        }
    }

    /// The terms, in order.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// The reward at this state (≤ 0).
    #[inline]
    pub fn eval(&self, data: &Data) -> f64 {
        -self
            .terms
            .iter()
            .map(|t| t.weight * (t.residual)(data))
            .sum::<f64>()
    }

    /// Each term's weighted value `−wᵢ · nᵢ`, in order, into `out`.
    pub fn eval_terms(&self, data: &Data, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.terms.iter().map(|t| -t.weight * (t.residual)(data)));
    }
}
