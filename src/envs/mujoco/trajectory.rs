//! What a run of a MuJoCo robot records: its metrics and reward terms at
//! every control interval, and the joint positions to redraw it.

use serde::Serialize;

use super::MujocoError;

/// One recorded instant (every control interval).
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// Simulated time (s).
    pub time: f64,
    /// Index of the plan in force.
    pub plan: usize,
    /// The robot's metrics.
    pub metrics: Vec<f64>,
    /// Weighted value of each term in [`Trajectory::term_names`]; `None`
    /// where the plan in force has no such term.
    pub terms: Vec<Option<f64>>,
    /// Joint positions, enough to redraw the instant (`lingo mpc --video`).
    #[serde(skip)]
    pub qpos: Vec<f64>,
}

/// What a run recorded.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Trajectory {
    /// Names of [`Row::metrics`].
    pub metric_names: Vec<String>,
    /// Names of [`Row::terms`]: every term of every plan, in order of
    /// first appearance.
    pub term_names: Vec<String>,
    /// Rows in time order.
    pub rows: Vec<Row>,
}

impl Trajectory {
    /// A metric's column; a name the robot does not record is an error
    /// (a task's check cannot silently read nothing).
    pub fn metric(&self, name: &str) -> Result<Vec<f64>, MujocoError> {
        let i = self
            .metric_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| MujocoError::UnknownMetric {
                name: name.into(),
                known: self.metric_names.join(", "),
            })?;
        Ok(self.rows.iter().map(|r| r.metrics[i]).collect())
    }

    /// Times.
    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r.time).collect()
    }

    /// The trajectory as CSV: time, plan, metrics, then each term's
    /// weighted value as `reward.NAME` (empty where a plan lacks the term).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("time,plan");
        for n in &self.metric_names {
            s.push(',');
            s.push_str(n);
        }
        for n in &self.term_names {
            s.push_str(",reward.");
            s.push_str(n);
        }
        s.push('\n');
        for r in &self.rows {
            s.push_str(&format!("{:.4},{}", r.time, r.plan));
            for m in &r.metrics {
                s.push_str(&format!(",{m:.6}"));
            }
            for t in &r.terms {
                match t {
                    Some(v) => s.push_str(&format!(",{v:.6}")),
                    None => s.push(','),
                }
            }
            s.push('\n');
        }
        s
    }
}
