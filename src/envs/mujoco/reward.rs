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

/// The terms of a plan as a robot declares them: keyed by name, in the
/// order first declared. A setter call that names a term again changes
/// it where it stands, or with [`Terms::remove`] disables it; `T` is what
/// the robot keeps per term until it builds the [`Reward`] (a residual
/// closure, or a description of one).
///
/// ```
/// use lingo::envs::mujoco::Terms;
/// let mut t = Terms::new();
/// t.set("height", 1.0, 0.3);
/// t.set("pitch", 0.6, 0.0);
/// t.set("height", 2.0, 0.5);
/// t.remove("pitch");
/// assert_eq!(t.iter().collect::<Vec<_>>(), [("height", 2.0, &0.5)]);
/// ```
#[derive(Clone, Debug)]
pub struct Terms<T> {
    entries: Vec<(String, f64, T)>,
}

impl<T> Default for Terms<T> {
    fn default() -> Self {
        Terms {
            entries: Vec::new(),
        }
    }
}

impl<T> Terms<T> {
    /// No terms.
    pub fn new() -> Self {
        Self::default()
    }

    /// Declare `name` with `weight`: a new name goes last, a known one is
    /// replaced in place (so the order of the reward's sum stays fixed).
    pub fn set(&mut self, name: &str, weight: f64, value: T) {
        match self.entries.iter_mut().find(|(n, _, _)| n == name) {
            Some(slot) => *slot = (name.into(), weight, value),
            None => self.entries.push((name.into(), weight, value)),
        }
    }

    /// Disable `name` (nothing happens if it is not declared).
    pub fn remove(&mut self, name: &str) {
        self.entries.retain(|(n, _, _)| n != name);
    }

    /// Name, weight and value of each term, in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, f64, &T)> {
        self.entries.iter().map(|(n, w, v)| (n.as_str(), *w, v))
    }

    /// The reward: each term's value made a residual by `residual`.
    pub fn into_reward(self, mut residual: impl FnMut(T) -> Residual) -> Reward {
        Reward::new(
            self.entries
                .into_iter()
                .map(|(name, weight, v)| Term {
                    name,
                    weight,
                    residual: residual(v),
                })
                .collect(),
        )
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
