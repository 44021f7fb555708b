//! The sample-efficiency experiment: its runs (every algorithm on every
//! seed, each in its own directory, resumed from its checkpoint), and
//! their statistics — evaluation curves lined up by step mark, summarised
//! as a table (mean and range per mark) and as bands for a chart.
//! `lingo experiment sample-efficiency` shows progress and prints these.

use std::path::{Path, PathBuf};

use super::config::{Algo, TrainConfig};
use super::env::Env;
use super::teacher::Teacher;
use super::trainer::{Stopped, Trainer};
use super::RlError;

/// One run's evaluations: step and success rate.
pub type Curve = Vec<(u64, f64)>;

/// Each algorithm's name and its runs' curves, in run order.
pub type Curves = Vec<(String, Vec<Curve>)>;

/// A run's checkpoint, in its directory.
pub const CHECKPOINT: &str = "checkpoint.ckpt";

/// One run of an experiment.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunSpec {
    /// The algorithm.
    pub algo: Algo,
    /// The seed.
    pub seed: u64,
    /// Where its checkpoint and files go: `OUT/ALGO-seedK`.
    pub dir: PathBuf,
}

/// Every algorithm on seeds `0..seeds`, in that order, under `out`.
///
/// ```
/// use lingo::rl::{config::Algo, experiment::runs};
/// let r = runs(std::path::Path::new("out"), &[Algo::Td3, Algo::Rlingua], 2);
/// assert_eq!(r.len(), 4);
/// assert_eq!(r[1].dir, std::path::Path::new("out/td3-seed1"));
/// ```
pub fn runs(out: &Path, algos: &[Algo], seeds: u64) -> Vec<RunSpec> {
    algos
        .iter()
        .flat_map(|&algo| {
            (0..seeds).map(move |seed| RunSpec {
                algo,
                seed,
                dir: out.join(format!("{}-seed{seed}", algo.name())),
            })
        })
        .collect()
}

/// Run `specs` in order on `env`, the guided ones with `teacher`. A run
/// with a checkpoint in its directory is picked up where it stopped (to
/// at least `steps`); any other starts from `config(spec)`. `train` runs
/// one trainer to its budget (the caller shows progress and writes its
/// files). Returns each algorithm's curves, in `specs` order, or `None`
/// when a run was interrupted: running the same specs again resumes.
pub fn run_all<En: Env, Er: From<RlError>>(
    specs: &[RunSpec],
    steps: u64,
    env: &mut En,
    mut teacher: Option<&mut dyn Teacher>,
    mut config: impl FnMut(&RunSpec) -> Result<TrainConfig, Er>,
    mut train: impl FnMut(
        &RunSpec,
        &mut Trainer,
        &mut En,
        Option<&mut dyn Teacher>,
    ) -> Result<Stopped, Er>,
) -> Result<Option<Curves>, Er> {
    let mut curves: Curves = Vec::new();
    for spec in specs {
        std::fs::create_dir_all(&spec.dir).map_err(|source| RlError::Io {
            path: spec.dir.display().to_string(),
            source,
        })?;
        let ckpt = spec.dir.join(CHECKPOINT);
        let mut t = if ckpt.exists() {
            let mut t = Trainer::load(&ckpt)?;
            t.set_steps(steps.max(t.env_steps()));
            t
        } else {
            Trainer::new(config(spec)?, &*env)?
        };
        let guided = spec.algo.guided();
        let teacher: Option<&mut dyn Teacher> = match teacher.as_mut() {
            Some(t) if guided => Some(&mut **t),
            _ => None,
        };
        if train(spec, &mut t, env, teacher)? == Stopped::Interrupted {
            return Ok(None);
        }
        let curve: Curve = t.history().iter().map(|p| (p.step, p.success)).collect();
        add_curve(&mut curves, spec.algo, curve);
    }
    Ok(Some(curves))
}

/// File `curve` under `algo`: with the previous run's when it is the same
/// algorithm's (runs come grouped, as [`runs`] lists them).
pub fn add_curve(curves: &mut Curves, algo: Algo, curve: Curve) {
    match curves.last_mut() {
        Some((name, runs)) if name == algo.name() => runs.push(curve),
        _ => curves.push((algo.name().to_string(), vec![curve])),
    }
}

/// A table column: its step and one success rate per run.
pub type Column = (u64, Vec<f64>);

/// Evaluation points by column: the start (each run's first evaluation,
/// after any warm start), then one per mark k·`every`, holding each run's
/// first evaluation at or past the mark. A warm start that ends past a
/// mark makes its first evaluation both the start and that mark's, so runs
/// whose warm starts end either side of a mark still line up.
pub fn aligned(runs: &[Curve], every: u64) -> Vec<Column> {
    let every = every.max(1);
    let Some(first_steps) = runs
        .iter()
        .map(|r| r.first().map(|p| p.0))
        .collect::<Option<Vec<u64>>>()
    else {
        return Vec::new();
    };
    let start = first_steps.iter().copied().min().unwrap_or(0);
    let mut columns = vec![(start, runs.iter().map(|r| r[0].1).collect::<Vec<f64>>())];
    let mut marks: std::collections::BTreeMap<u64, Vec<f64>> = Default::default();
    for run in runs {
        let mut seen = std::collections::BTreeSet::new();
        for &(step, success) in run {
            let mark = step / every * every;
            if mark > 0 && seen.insert(mark) {
                marks.entry(mark).or_default().push(success);
            }
        }
    }
    columns.extend(marks);
    columns
}

/// The mean (0 for none).
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The least (∞ for none).
pub fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The greatest (−∞ for none).
pub fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// What an experiment ran, as its table's caption says.
#[derive(Clone, Copy, Debug)]
pub struct Setup<'a> {
    /// The env's name.
    pub env: &'a str,
    /// Seeds per algorithm.
    pub seeds: u64,
    /// Episodes per evaluation.
    pub eval_episodes: usize,
    /// Steps between evaluations.
    pub eval_every: u64,
}

/// The Markdown table of `curves` (per algorithm, one curve per seed):
/// mean success and its range at the start and at every mark.
pub fn summary_table(x: &Setup, curves: &[(String, Vec<Curve>)], controller: f64) -> String {
    let mut s = format!(
        "{} — mean evaluation success over {} seeds ({} episodes each; min–max in brackets); controller alone {:.2}\n\n",
        x.env, x.seeds, x.eval_episodes, controller
    );
    let per_algo: Vec<(&str, Vec<Column>)> = curves
        .iter()
        .map(|(name, runs)| (name.as_str(), aligned(runs, x.eval_every)))
        .collect();
    // Columns: the start (after any warm start), then every mark any
    // algorithm reached; an algorithm that stopped earlier shows "–".
    let marks: std::collections::BTreeSet<u64> = per_algo
        .iter()
        .flat_map(|(_, cols)| cols.iter().skip(1).map(|c| c.0))
        .collect();
    s.push_str("| algorithm | start |");
    for mark in &marks {
        s.push_str(&format!(" {}k |", *mark as f64 / 1000.0));
    }
    s.push_str("\n|---|");
    s.push_str(&"---:|".repeat(marks.len() + 1));
    s.push('\n');
    let cell = |v: &[f64]| format!(" {:.2} [{:.2}–{:.2}] |", mean(v), min(v), max(v));
    for (name, cols) in &per_algo {
        s.push_str(&format!("| {name} |"));
        if let Some((_, v)) = cols.first() {
            s.push_str(&cell(v));
        }
        for mark in &marks {
            match cols.iter().skip(1).find(|c| c.0 == *mark) {
                Some((_, v)) => s.push_str(&cell(v)),
                None => s.push_str(" – |"),
            }
        }
        s.push('\n');
    }
    s
}

/// A chart's band: a name and (step, mean, min, max) points.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// The algorithm.
    pub name: String,
    /// Step, mean, min and max success.
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// One band per algorithm: its runs' mean and range at each mark.
pub fn bands(curves: &[(String, Vec<Curve>)], eval_every: u64) -> Vec<Band> {
    curves
        .iter()
        .map(|(name, runs)| Band {
            name: name.clone(),
            // A mark the warm start ran past shares the start's
            // evaluations: it is drawn at the start, not before it, so the
            // line never runs backwards.
            points: aligned(runs, eval_every)
                .into_iter()
                .scan(0u64, |x, (s, v)| {
                    *x = s.max(*x);
                    Some((*x as f64, mean(&v), min(&v), max(&v)))
                })
                .collect(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_line_up_by_mark_whichever_side_of_it_their_warm_start_ends() {
        // One warm start ended past the 5k mark, the other just before it.
        let past = vec![(5263, 0.6), (10043, 0.7)];
        let before = vec![(4494, 0.5), (5014, 0.6), (10040, 0.8)];
        let cols = aligned(&[past, before], 5000);
        assert_eq!(
            cols,
            [
                (4494, vec![0.6, 0.5]),
                (5000, vec![0.6, 0.6]),
                (10000, vec![0.7, 0.8])
            ]
        );
    }
}
