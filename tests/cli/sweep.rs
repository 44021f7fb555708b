//! `lingo sweep`: units run, recorded, resumed after a kill, split into
//! shards and Slurm array tasks that add up to the whole, and reported.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{lingo, repo, text};

/// A programs directory as a sweep takes it: the bundled face-sunrise
/// program, the same task written with Python habits (machine-fixable),
/// a hopeless answer, and the bundled touch-apple program.
fn programs(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lingo-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for task in ["face-sunrise", "touch-apple"] {
        std::fs::create_dir_all(dir.join("programs").join(task)).unwrap();
    }
    let copy =
        |from: &str, to: &str| std::fs::copy(repo(from), dir.join("programs").join(to)).unwrap();
    copy(
        "examples/rewards/quadruped_face_sunrise.rhai",
        "face-sunrise/a_bundled.rhai",
    );
    copy(
        "examples/rewards/manipulator_touch_apple.rhai",
        "touch-apple/a_bundled.rhai",
    );
    std::fs::write(
        dir.join("programs/face-sunrise/b_python.md"),
        "Sure:\n```python\nreset_reward()\nset_torso_targets(0.3, 0.0, 0.0, None, [0.0, 0.0], 0.0, None)\nexecute_plan(4)\n```\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("programs/face-sunrise/c_hopeless.md"),
        "I cannot help with that.\n",
    )
    .unwrap();
    dir
}

fn sweep(dir: &Path, extra: &[&str]) -> std::process::Output {
    let programs = dir.join("programs").display().to_string();
    let mut args = vec![
        "sweep",
        "--programs",
        &programs,
        "--seeds",
        "2",
        "--seconds",
        "0.2",
    ];
    args.extend_from_slice(extra);
    lingo(&args)
}

/// The records of a results file by unit key, without the wall time (the
/// one field that differs from run to run).
fn rows(paths: &[PathBuf]) -> BTreeMap<(String, String, String, u64), serde_json::Value> {
    let mut rows = BTreeMap::new();
    for path in paths {
        for line in std::fs::read_to_string(path).unwrap().lines() {
            let Ok(mut v) = serde_json::from_str::<serde_json::Value>(line) else {
                continue;
            };
            v.as_object_mut().unwrap().remove("wall_s");
            let key = (
                v["task"].as_str().unwrap().to_string(),
                v["program"].as_str().unwrap().to_string(),
                v["program_hash"].as_str().unwrap().to_string(),
                v["seed"].as_u64().unwrap(),
            );
            assert!(rows.insert(key, v).is_none(), "a unit recorded twice");
        }
    }
    rows
}

#[test]
fn a_sweep_records_every_unit_resumes_after_a_kill_and_reports() {
    let dir = programs("resume");
    let out = dir.join("runs.jsonl");
    let out_s = out.display().to_string();
    let first = sweep(&dir, &["--out", &out_s]);
    assert!(first.status.success(), "{}", text(&first.stderr));
    assert!(
        text(&first.stdout).starts_with("ran 8 unit(s)"),
        "{}",
        text(&first.stdout)
    );
    let all = rows(std::slice::from_ref(&out));
    assert_eq!(all.len(), 8);
    let checked: Vec<&str> = all
        .values()
        .map(|r| r["checked"]["status"].as_str().unwrap())
        .collect();
    assert_eq!(checked.iter().filter(|c| **c == "repaired").count(), 2);
    assert_eq!(checked.iter().filter(|c| **c == "never").count(), 2);
    for r in all.values() {
        assert_eq!(r["commit"].as_str().unwrap().len(), 7, "{r}");
    }

    // Nothing to do again.
    let again = sweep(&dir, &["--out", &out_s]);
    assert!(
        text(&again.stdout).starts_with("ran 0 unit(s)"),
        "{}",
        text(&again.stdout)
    );

    // A kill mid-write: the last record gone, half a line in its place.
    let kept: Vec<String> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .take(7)
        .map(String::from)
        .collect();
    std::fs::write(&out, format!("{}\n{{\"task\":\"touch-ap", kept.join("\n"))).unwrap();
    let resumed = sweep(&dir, &["--out", &out_s]);
    assert!(
        text(&resumed.stdout).starts_with("ran 1 unit(s)"),
        "{}",
        text(&resumed.stdout)
    );
    assert!(
        text(&resumed.stderr).contains("skipped 1 line"),
        "{}",
        text(&resumed.stderr)
    );
    assert_eq!(
        rows(std::slice::from_ref(&out)),
        all,
        "the resumed sweep records the same rows"
    );

    let png = dir.join("pass.png").display().to_string();
    let report = lingo(&["sweep", "report", &out_s, "--plot", &png]);
    let report_text = text(&report.stdout);
    assert!(report.status.success(), "{}", text(&report.stderr));
    assert!(report_text.contains("face-sunrise"), "{report_text}");
    // One round of machine fixes made the Python-style answer run.
    assert!(
        report_text.contains("b_python.md 0.00 (fixed in 1)")
            || report_text.contains("b_python.md 0.50 (fixed in 1)")
            || report_text.contains("b_python.md 1.00 (fixed in 1)"),
        "{report_text}"
    );
    assert!(
        report_text.contains(
            "2 of 4 (50%): 1 ran after repair (machine fixes or the model's), 1 never checked"
        ),
        "{report_text}"
    );
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let json = lingo(&["sweep", "report", &out_s, "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["tasks"].as_array().unwrap().len(), 2);
    assert_eq!(v["pass_rate"].as_array().unwrap().len(), 3);
}

#[test]
fn shards_and_slurm_array_tasks_add_up_to_the_whole_sweep() {
    let dir = programs("shards");
    let whole = dir.join("whole.jsonl");
    assert!(sweep(&dir, &["--out", &whole.display().to_string()])
        .status
        .success());
    let parts: Vec<PathBuf> = (1..=3)
        .map(|i| dir.join(format!("part{i}.jsonl")))
        .collect();
    for (i, part) in parts.iter().enumerate() {
        let shard = format!("{}/3", i + 1);
        let run = sweep(
            &dir,
            &["--shard", &shard, "--out", &part.display().to_string()],
        );
        assert!(run.status.success(), "{}", text(&run.stderr));
    }
    let expected = rows(&[whole]);
    assert_eq!(rows(&parts), expected);

    // The Slurm array job, its tasks run here one after the other.
    let out = dir.join("slurm/runs.jsonl").display().to_string();
    let emitted = sweep(&dir, &["--emit", "slurm", "--jobs", "2", "--out", &out]);
    assert!(emitted.status.success(), "{}", text(&emitted.stderr));
    let script = dir.join("sweep.sbatch");
    std::fs::write(&script, &emitted.stdout).unwrap();
    let script_text = text(&emitted.stdout);
    assert!(script_text.contains("#SBATCH --array=1-2"), "{script_text}");
    std::fs::create_dir_all(dir.join("slurm")).unwrap();
    for id in ["1", "2"] {
        let run = Command::new("bash")
            .arg(&script)
            .env("SLURM_ARRAY_TASK_ID", id)
            .output()
            .unwrap();
        assert!(run.status.success(), "{}", text(&run.stderr));
    }
    let shards: Vec<PathBuf> = (1..=2)
        .map(|i| dir.join(format!("slurm/runs.shard-{i}-of-2.jsonl")))
        .collect();
    assert_eq!(rows(&shards), expected);
    let a = shards[0].display().to_string();
    let b = shards[1].display().to_string();
    let report = lingo(&["sweep", "report", &a, &b]);
    assert!(
        text(&report.stdout).contains("touch-apple"),
        "{}",
        text(&report.stdout)
    );
}

#[test]
fn sweep_refuses_what_it_cannot_run() {
    let missing = lingo(&[
        "sweep",
        "--tasks",
        "face-sunrise",
        "--programs",
        "/nonexistent",
        "--seeds",
        "1",
    ]);
    assert_eq!(missing.status.code(), Some(2), "{}", text(&missing.stderr));
    let typo = lingo(&["sweep", "--tasks", "face-sunrse", "--seeds", "1"]);
    assert!(
        text(&typo.stderr).contains("did you mean `face-sunrise`"),
        "{}",
        text(&typo.stderr)
    );
    let shard = lingo(&["sweep", "--shard", "3/2"]);
    assert_eq!(shard.status.code(), Some(2));
    let none = lingo(&["sweep", "report", "/nonexistent.jsonl"]);
    assert_eq!(none.status.code(), Some(2), "{}", text(&none.stderr));
}

/// What a loopback model reads of a request: every message's text, and
/// the last user message's.
fn texts(request: &crate::chat_server::Received) -> (Vec<String>, String) {
    let messages: Vec<&serde_json::Value> = request.body["messages"]
        .as_array()
        .unwrap()
        .iter()
        .collect();
    let content = |m: &serde_json::Value| m["content"].as_str().unwrap_or("").to_string();
    let last_user = messages
        .iter()
        .rev()
        .find(|m| m["role"] == "user")
        .map(|m| content(m))
        .unwrap_or_default();
    (messages.into_iter().map(content).collect(), last_user)
}

/// The model behind a loopback Chat Completions server: the Motion
/// Descriptor echoes the instruction; the Reward Coder's answer depends on
/// the sampling seed — sample 1 writes a valid program, sample 2 one the
/// checker rejects and its repair fixes, sample 3 no program at all, even
/// when shown the diagnostics.
fn model(request: &crate::chat_server::Received, _: usize) -> crate::chat_server::Reply {
    use crate::chat_server::{completion, ok};
    let (messages, last_user) = texts(request);
    if messages[0].starts_with("You describe how") {
        return ok(completion(&format!(
            "The robot should do this: {last_user}"
        )));
    }
    let everything: String = messages.concat();
    let (valid, broken) = if everything.contains("sunrise") {
        (
            std::fs::read_to_string(repo("examples/rewards/quadruped_face_sunrise.rhai")).unwrap(),
            "reset_reward();\nset_torso_targets(0.3);\nexecute_plan(4);\n",
        )
    } else {
        (
            std::fs::read_to_string(repo("examples/rewards/manipulator_touch_apple.rhai")).unwrap(),
            "set_l2_distance_reward(\"palm\");\nexecute_plan(2);\n",
        )
    };
    let repairing = last_user.starts_with("lingo rejected the program");
    let answer = match (request.body["seed"].as_u64().unwrap_or(0) % 3, repairing) {
        (1, _) | (2, true) => format!("```rhai\n{valid}```\n"),
        (2, false) => format!("```rhai\n{broken}```\n"),
        _ => "I am sorry, I cannot write reward code for that.".to_string(),
    };
    ok(completion(&answer))
}

#[test]
fn a_sweep_asks_a_model_for_programs_repairs_them_runs_and_reports() {
    let server = crate::chat_server::serve_with(model);
    let dir = std::env::temp_dir().join(format!("lingo-sweep-{}-samples", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("runs.jsonl");
    let run = || {
        Command::new(env!("CARGO_BIN_EXE_lingo"))
            .args([
                "sweep",
                "--tasks",
                "face-sunrise,touch-apple",
                "--samples",
                "3",
                "--seeds",
                "2",
            ])
            .args(["--seconds", "0.2", "--repair-rounds", "1", "--out"])
            .arg(&out)
            .env("OPENAI_BASE_URL", &server.url)
            .env("OPENAI_MODEL", "loopback")
            .env_remove("OPENAI_API_KEY")
            .output()
            .unwrap()
    };
    let first = run();
    assert!(first.status.success(), "{}", text(&first.stderr));
    assert!(
        text(&first.stdout).starts_with("ran 12 unit(s)"),
        "{}",
        text(&first.stdout)
    );
    let samples = dir.join("runs.programs");
    for task in ["face-sunrise", "touch-apple"] {
        for i in 1..=3 {
            let stem = samples.join(task).join(format!("sample-0{i}"));
            assert!(
                stem.with_extension("md").is_file()
                    && stem.with_extension("transcript.json").is_file()
            );
        }
    }
    let all = rows(std::slice::from_ref(&out));
    let status = |task: &str, seed: u64| -> Vec<String> {
        let mut s: Vec<String> = all
            .values()
            .filter(|r| r["task"] == task && r["seed"] == seed)
            .map(|r| format!("{} {}", r["checked"]["status"], r["checked"]["rounds"]))
            .collect();
        s.sort();
        s
    };
    for task in ["face-sunrise", "touch-apple"] {
        assert_eq!(
            status(task, 0),
            [r#""first" null"#, r#""never" null"#, r#""repaired" 1"#],
            "{task}"
        );
    }
    // 2 tasks x (1 description + 3 first answers + 2 repairs) for the
    // descriptor-and-coder pipeline; a rerun asks for nothing more.
    let asked = server.received.lock().unwrap().len();
    assert_eq!(asked, 2 * (3 + 3 + 2), "requests to the model");
    let again = run();
    assert!(
        text(&again.stdout).starts_with("ran 0 unit(s)"),
        "{}",
        text(&again.stdout)
    );
    assert_eq!(server.received.lock().unwrap().len(), asked);

    let report = lingo(&["sweep", "report", &out.display().to_string()]);
    let report_text = text(&report.stdout);
    assert!(
        report_text.contains("programs that would not have run without lingo's checker: 4 of 6 (67%): 2 ran after repair (machine fixes or the model's), 2 never checked"),
        "{report_text}"
    );
}

#[test]
fn the_baseline_arm_runs_the_bundled_primitive_programs_and_a_machine_fixed_one() {
    let dir = std::env::temp_dir().join(format!("lingo-sweep-{}-baseline", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("baseline.jsonl");
    // The bundled baseline programs of two manipulator tasks.
    let run = lingo(&[
        "sweep",
        "--baseline",
        "--tasks",
        "touch-apple,open-drawer",
        "--seeds",
        "2",
        "--out",
        &out.display().to_string(),
    ]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let bundled = rows(std::slice::from_ref(&out));
    assert_eq!(bundled.len(), 4);
    for ((task, program, _, _), row) in &bundled {
        assert!(
            program.starts_with("examples/baselines/manipulator_"),
            "{program}"
        );
        assert_eq!(row["success"], true, "{task}: {}", row["measured"]);
        assert_eq!(row["checked"]["status"], "first");
    }
    // A task without a bundled baseline program, named, is refused.
    let refused = lingo(&[
        "sweep",
        "--baseline",
        "--tasks",
        "flip-box",
        "--out",
        &out.display().to_string(),
    ]);
    assert!(!refused.status.success());
    assert!(text(&refused.stderr).contains("no bundled baseline program"));
    // A Python-habits answer to the baseline prompt runs after its fixes;
    // a reward program in the baseline arm never checks.
    let programs = dir.join("programs/touch-apple");
    std::fs::create_dir_all(&programs).unwrap();
    std::fs::write(
        programs.join("a_python.md"),
        "```python\napple = get_object_position(\"apple\")\nend_effector_to([apple[0], apple[1], apple[2] + 0.02])\n```\n",
    )
    .unwrap();
    std::fs::copy(
        repo("examples/rewards/manipulator_touch_apple.rhai"),
        programs.join("b_reward.rhai"),
    )
    .unwrap();
    let out2 = dir.join("answers.jsonl");
    let run = lingo(&[
        "sweep",
        "--baseline",
        "--programs",
        &dir.join("programs").display().to_string(),
        "--seeds",
        "1",
        "--out",
        &out2.display().to_string(),
    ]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let answers = rows(std::slice::from_ref(&out2));
    let by_file = |f: &str| answers.iter().find(|(k, _)| k.1.ends_with(f)).unwrap().1;
    assert_eq!(by_file("a_python.md")["checked"]["status"], "repaired");
    assert_eq!(by_file("a_python.md")["success"], true);
    assert_eq!(by_file("b_reward.rhai")["checked"]["status"], "never");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_unit_under_the_papers_reward_layer_is_another_unit_and_reports_apart() {
    let dir = std::env::temp_dir().join(format!("lingo-sweep-{}-profile", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("runs.jsonl").display().to_string();
    let run = |profile: &str| {
        lingo(&[
            "sweep",
            "--tasks",
            "face-sunrise",
            "--seeds",
            "1",
            "--seconds",
            "0.2",
            "--profile",
            profile,
            "--out",
            &out,
        ])
    };
    let lingo_run = run("lingo");
    assert!(lingo_run.status.success(), "{}", text(&lingo_run.stderr));
    let paper = run("l2r");
    assert!(paper.status.success(), "{}", text(&paper.stderr));
    // The second run ran its unit rather than finding it done.
    assert!(
        text(&paper.stdout).contains("ran 1 unit(s)"),
        "{}",
        text(&paper.stdout)
    );
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["profile"], "lingo");
    assert_eq!(
        lines[0]["program"],
        "examples/rewards/quadruped_face_sunrise.rhai"
    );
    assert_eq!(lines[1]["profile"], "l2r");
    assert_eq!(
        lines[1]["program"],
        "examples/rewards/l2r/face-sunrise.rhai"
    );
    let report = lingo(&["sweep", "report", &out]);
    assert!(!report.status.success());
    assert!(
        text(&report.stderr).contains("several reward profiles"),
        "{}",
        text(&report.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A loopback model answering the Code-as-Policies prompt: sample 1 a valid
/// primitive program, sample 2 a reward program first (which the checker
/// rejects against the baseline schema) and the primitive one when shown
/// the diagnostics.
fn baseline_model(request: &crate::chat_server::Received, _: usize) -> crate::chat_server::Reply {
    use crate::chat_server::{completion, ok};
    let (messages, last_user) = texts(request);
    let first = &messages[0];
    assert!(
        first.contains("Code as Policies") && first.contains("get_object_position"),
        "not the baseline prompt: {first}"
    );
    let valid =
        std::fs::read_to_string(repo("examples/baselines/manipulator_touch_apple.rhai")).unwrap();
    let repairing = last_user.starts_with("lingo rejected the program");
    let answer = match (request.body["seed"].as_u64().unwrap_or(0) % 2, repairing) {
        (1, _) | (0, true) => format!("```rhai\n{valid}```\n"),
        _ => "```rhai\nset_l2_distance_reward(\"palm\", \"apple\");\nexecute_plan(2);\n```\n"
            .to_string(),
    };
    ok(completion(&answer))
}

#[test]
fn the_baseline_arm_asks_the_model_with_the_baseline_prompt() {
    let server = crate::chat_server::serve_with(baseline_model);
    let dir = std::env::temp_dir().join(format!("lingo-sweep-{}-cap-samples", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("cap.jsonl");
    let run = Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args([
            "sweep",
            "--baseline",
            "--tasks",
            "touch-apple",
            "--samples",
            "2",
            "--seeds",
            "1",
        ])
        .args(["--repair-rounds", "1", "--out"])
        .arg(&out)
        .env("OPENAI_BASE_URL", &server.url)
        .env("OPENAI_MODEL", "loopback")
        .env_remove("OPENAI_API_KEY")
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", text(&run.stderr));
    let all = rows(std::slice::from_ref(&out));
    let mut status: Vec<String> = all
        .values()
        .map(|r| format!("{} {}", r["checked"]["status"], r["success"]))
        .collect();
    status.sort();
    assert_eq!(status, [r#""first" true"#, r#""repaired" true"#]);
    // One answer each, and one repair.
    assert_eq!(server.received.lock().unwrap().len(), 3);
    assert!(dir
        .join("cap.programs/touch-apple/sample-02.transcript.json")
        .is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
