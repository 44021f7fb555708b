//! Damped differential inverse kinematics posed as a small quadratic
//! program (solved with clarabel), so joint position and velocity limits
//! are constraints rather than clamps after the fact.
//!
//! Each iteration solves, for a joint step `dq`,
//!
//! ```text
//! minimise   ½‖J dq − e‖²_W + ½λ‖dq‖² + ½μ‖q + dq − q_rest‖²
//! subject to max(q_min, q₀ − v_max T) ≤ q + dq ≤ min(q_max, q₀ + v_max T)
//! ```
//!
//! where `e` is the grasp point's position and orientation error, `q₀` the
//! configuration the solve started from and `T` the control period.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector, Isometry3, UnitQuaternion, Vector3};

use super::kinematics::{grasp_pose, jacobian};
use super::model::PandaModel;

/// Tuning of the solver.
#[derive(Clone, Copy, Debug)]
pub struct IkSettings {
    /// Weight of the orientation error against the position error.
    pub orientation_weight: f64,
    /// Damping `λ`.
    pub damping: f64,
    /// Pull towards the rest configuration `μ` (keeps the elbow sensible).
    pub rest_weight: f64,
    /// Iterations per solve.
    pub iterations: usize,
    /// Stop when the position error is below this (m).
    pub tolerance: f64,
    /// Margin kept from the joint limits (rad).
    pub limit_margin: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            orientation_weight: 0.5,
            damping: 1e-4,
            rest_weight: 1e-6,
            iterations: 4,
            tolerance: 1e-5,
            limit_margin: 0.01,
        }
    }
}

/// Why a solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The QP solver did not converge.
    #[error("the IK quadratic program did not solve ({0})")]
    Solver(String),
    /// A non-finite value came in.
    #[error("non-finite joint angles or target")]
    NonFinite,
}

/// Joint angles that bring the grasp point to `target` (position and
/// orientation) from `q0`, moving no joint faster than its velocity limit
/// over `period` seconds.
///
/// ```
/// use lingo::envs::panda::{ik, kinematics, model::PandaModel};
/// let m = PandaModel::bundled();
/// let mut target = kinematics::grasp_pose(m, &m.neutral);
/// target.translation.vector.x += 0.02;
/// let q = ik::solve(m, &m.neutral, &target, 0.5, &ik::IkSettings::default()).unwrap();
/// let reached = kinematics::grasp_pose(m, &q).translation.vector;
/// assert!((reached - target.translation.vector).norm() < 1e-4);
/// ```
pub fn solve(
    m: &PandaModel,
    q0: &[f64; 7],
    target: &Isometry3<f64>,
    period: f64,
    s: &IkSettings,
) -> Result<[f64; 7], IkError> {
    if q0.iter().any(|v| !v.is_finite()) || !target.translation.vector.iter().all(|v| v.is_finite())
    {
        return Err(IkError::NonFinite);
    }
    let (lo, hi): ([f64; 7], [f64; 7]) = {
        let mut lo = [0.0; 7];
        let mut hi = [0.0; 7];
        for i in 0..7 {
            let j = &m.joints[i];
            let reach = j.velocity * period;
            lo[i] = (j.lower + s.limit_margin).max(q0[i] - reach);
            hi[i] = (j.upper - s.limit_margin).min(q0[i] + reach);
            // A start outside the limits may only move back inside.
            if lo[i] > hi[i] {
                let mid = q0[i].clamp(j.lower, j.upper);
                lo[i] = mid.min(q0[i]);
                hi[i] = mid.max(q0[i]);
            }
        }
        (lo, hi)
    };
    let mut q = *q0;
    let w = s.orientation_weight;
    for _ in 0..s.iterations {
        let current = grasp_pose(m, &q);
        let dp = target.translation.vector - current.translation.vector;
        let dr: UnitQuaternion<f64> = target.rotation * current.rotation.inverse();
        let drv = dr.scaled_axis();
        if dp.norm() < s.tolerance && drv.norm() < s.tolerance {
            break;
        }
        let jac = jacobian(m, &q);
        let mut e = DVector::zeros(6);
        e.fixed_rows_mut::<3>(0).copy_from(&dp);
        e.fixed_rows_mut::<3>(3).copy_from(&(drv * w));
        let mut jw = DMatrix::from_iterator(6, 7, jac.iter().copied());
        for c in 0..7 {
            for r in 3..6 {
                jw[(r, c)] *= w;
            }
        }
        let mut p = jw.transpose() * &jw;
        let mut lin = -(jw.transpose() * &e);
        for i in 0..7 {
            p[(i, i)] += s.damping + s.rest_weight;
            lin[i] += s.rest_weight * (q[i] - m.neutral[i]);
        }
        let dq = qp(&p, &lin, &lo, &hi, &q)?;
        for i in 0..7 {
            q[i] = (q[i] + dq[i]).clamp(lo[i], hi[i]);
        }
    }
    Ok(q)
}

/// `min ½ xᵀPx + cᵀx` subject to `lo − q ≤ x ≤ hi − q`.
///
/// The problem is convex, so any point that satisfies its KKT conditions
/// is the solution. Two cheap guesses are tried first, each checked
/// exactly: the unconstrained minimiser `−P⁻¹c` (one 7×7 Cholesky solve),
/// then a few rounds of a primal-dual active set (Hintermüller, Ito and
/// Kunisch 2002): fix the joints at the limits they cross, solve for the
/// rest, free those whose multiplier has the wrong sign. clarabel's
/// interior-point run is called only when neither settles, and is the
/// reference the cheap paths are tested against.
fn qp(
    p: &DMatrix<f64>,
    c: &DVector<f64>,
    lo: &[f64; 7],
    hi: &[f64; 7],
    q: &[f64; 7],
) -> Result<[f64; 7], IkError> {
    let l: [f64; 7] = std::array::from_fn(|i| lo[i] - q[i]);
    let u: [f64; 7] = std::array::from_fn(|i| hi[i] - q[i]);
    if let Some(x) = active_set(p, c, &l, &u) {
        return Ok(x);
    }
    qp_constrained(p, c, lo, hi, q)
}

/// Which bound a variable is held at.
#[derive(Clone, Copy, PartialEq)]
enum Bound {
    Free,
    Lower,
    Upper,
}

/// The box-constrained QP's solution by a primal-dual active set, or
/// `None` if it does not settle in a few rounds.
fn active_set(p: &DMatrix<f64>, c: &DVector<f64>, l: &[f64; 7], u: &[f64; 7]) -> Option<[f64; 7]> {
    const ROUNDS: usize = 8;
    // Feasibility slack, far below the IK's 1e-5 m tolerance.
    const EPS: f64 = 1e-12;
    let mut set = [Bound::Free; 7];
    for _ in 0..ROUNDS {
        // Solve for the free joints with the others at their bounds.
        let free: Vec<usize> = (0..7).filter(|&i| set[i] == Bound::Free).collect();
        let mut x = [0.0; 7];
        for i in 0..7 {
            x[i] = match set[i] {
                Bound::Lower => l[i],
                Bound::Upper => u[i],
                Bound::Free => 0.0,
            };
        }
        if !free.is_empty() {
            let pf = DMatrix::from_fn(free.len(), free.len(), |r, k| p[(free[r], free[k])]);
            let rhs = DVector::from_fn(free.len(), |r, _| {
                let i = free[r];
                -c[i]
                    - (0..7)
                        .filter(|&k| set[k] != Bound::Free)
                        .map(|k| p[(i, k)] * x[k])
                        .sum::<f64>()
            });
            let xf = pf.cholesky()?.solve(&rhs);
            for (r, &i) in free.iter().enumerate() {
                x[i] = xf[r];
            }
        }
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        // KKT: free joints within bounds; at a lower bound the gradient
        // pushes down (g ≥ 0), at an upper bound up (g ≤ 0).
        let mut next = set;
        for i in 0..7 {
            let g = c[i] + (0..7).map(|k| p[(i, k)] * x[k]).sum::<f64>();
            next[i] = match set[i] {
                Bound::Free if x[i] < l[i] - EPS => Bound::Lower,
                Bound::Free if x[i] > u[i] + EPS => Bound::Upper,
                Bound::Lower if g < 0.0 => Bound::Free,
                Bound::Upper if g > 0.0 => Bound::Free,
                b => b,
            };
        }
        if next == set {
            return Some(std::array::from_fn(|i| x[i].clamp(l[i], u[i])));
        }
        set = next;
    }
    None
}

fn qp_constrained(
    p: &DMatrix<f64>,
    c: &DVector<f64>,
    lo: &[f64; 7],
    hi: &[f64; 7],
    q: &[f64; 7],
) -> Result<[f64; 7], IkError> {
    let rows: Vec<Vec<f64>> = (0..7)
        .map(|r| {
            (0..7)
                .map(|k| if k >= r { p[(r, k)] } else { 0.0 })
                .collect()
        })
        .collect();
    let pm = CscMatrix::from(rows.iter().map(|r| r.iter()));
    let a_rows: Vec<Vec<f64>> = (0..14)
        .map(|r| {
            (0..7)
                .map(|k| match (r < 7, r % 7 == k) {
                    (true, true) => 1.0,
                    (false, true) => -1.0,
                    _ => 0.0,
                })
                .collect()
        })
        .collect();
    let am = CscMatrix::from(a_rows.iter().map(|r| r.iter()));
    let mut b = Vec::with_capacity(14);
    b.extend((0..7).map(|i| hi[i] - q[i]));
    b.extend((0..7).map(|i| q[i] - lo[i]));
    let cones = [SupportedConeT::NonnegativeConeT(14)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .map_err(|e| IkError::Solver(format!("{e:?}")))?;
    let mut solver = DefaultSolver::new(&pm, c.as_slice(), &am, &b, &cones, settings)
        .map_err(|e| IkError::Solver(format!("{e:?}")))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = &solver.solution.x;
            Ok(std::array::from_fn(|i| x[i]))
        }
        other => Err(IkError::Solver(format!("{other:?}"))),
    }
}

/// The grasp orientation panda_gym asks for: pointing down, the hand's
/// yaw as at the neutral pose.
pub fn down_orientation(m: &PandaModel) -> UnitQuaternion<f64> {
    grasp_pose(m, &m.neutral).rotation
}

/// A pose at `p` with the downward orientation.
pub fn down_pose(m: &PandaModel, p: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(p.into(), down_orientation(m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 cm square of targets, 1 cm apart, each solved from the last
    /// solution within one 0.04 s control period.
    #[test]
    fn tracks_a_square_within_half_a_millimetre() {
        let m = PandaModel::bundled();
        let s = IkSettings::default();
        let start = grasp_pose(m, &m.neutral).translation.vector;
        let mut q = m.neutral;
        let mut worst: f64 = 0.0;
        for side in 0..4 {
            for k in 1..=10 {
                let t = k as f64 / 10.0 * 0.1;
                let offset = match side {
                    0 => Vector3::new(t, 0.0, 0.0),
                    1 => Vector3::new(0.1, t, 0.0),
                    2 => Vector3::new(0.1 - t, 0.1, 0.0),
                    _ => Vector3::new(0.0, 0.1 - t, 0.0),
                };
                let target = down_pose(m, start + offset);
                q = solve(m, &q, &target, 0.04, &s).unwrap();
                let err = (grasp_pose(m, &q).translation.vector - target.translation.vector).norm();
                worst = worst.max(err);
            }
        }
        assert!(worst < 5e-4, "worst error {worst}");
    }

    #[test]
    fn respects_joint_velocity_limits() {
        let m = PandaModel::bundled();
        let target = down_pose(m, Vector3::new(0.0, 0.3, 0.1));
        let q = solve(m, &m.neutral, &target, 0.04, &IkSettings::default()).unwrap();
        for (i, j) in m.joints.iter().enumerate() {
            assert!((q[i] - m.neutral[i]).abs() <= j.velocity * 0.04 + 1e-9);
        }
    }

    /// The active-set path gives clarabel's answer on random convex box
    /// QPs of the IK's size, with between none and all bounds binding.
    #[test]
    fn the_active_set_agrees_with_clarabel() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut settled = 0;
        for _ in 0..500 {
            let a = DMatrix::from_fn(6, 7, |_, _| rng.random_range(-1.0..1.0));
            let mut p = a.transpose() * &a;
            for i in 0..7 {
                p[(i, i)] += 1e-4;
            }
            let c = DVector::from_fn(7, |_, _| rng.random_range(-1.0..1.0));
            let q = [0.0; 7];
            let reach = rng.random_range(0.01..2.0);
            let lo = [-reach; 7];
            let hi: [f64; 7] = std::array::from_fn(|_| rng.random_range(0.0..reach));
            let reference = qp_constrained(&p, &c, &lo, &hi, &q).unwrap();
            let l: [f64; 7] = std::array::from_fn(|i| lo[i] - q[i]);
            let u: [f64; 7] = std::array::from_fn(|i| hi[i] - q[i]);
            if let Some(x) = active_set(&p, &c, &l, &u) {
                settled += 1;
                let cost = |x: &[f64; 7]| {
                    let v = DVector::from_column_slice(x);
                    0.5 * (v.transpose() * &p * &v)[0] + c.dot(&v)
                };
                assert!(
                    cost(&x) <= cost(&reference) + 1e-7,
                    "active set {x:?} costs more than clarabel's {reference:?}"
                );
                for i in 0..7 {
                    assert!(l[i] <= x[i] && x[i] <= u[i]);
                }
            }
        }
        assert!(settled > 450, "the active set settled on {settled} of 500");
    }
}
