//! `lingo generate`, `lingo chat` and `lingo grammar` as a user runs them,
//! offline on the bundled transcripts.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn lingo() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_lingo"));
    // Offline whatever the machine's environment says.
    c.env_remove("OPENAI_BASE_URL").env_remove("OPENAI_API_KEY");
    c
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lingo-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn generate_controller_offline_repairs_and_writes_program_and_transcript() {
    let dir = temp_dir("gen-controller");
    let out = lingo()
        .args(["generate", "controller", "--env", "PandaPickAndPlace"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("offline: replaying"), "{stderr}");
    assert!(stderr.contains("rejected: E0112"), "{stderr}");
    assert!(stderr.contains("code (repair round 1)"), "{stderr}");
    let program = std::fs::read_to_string(dir.join("panda_pick_and_place.rhai")).unwrap();
    let schema = lingo::envs::schema("panda-pick-and-place").unwrap();
    assert!(lingo::runtime::Controller::compile(&program, &schema).is_ok());
    let t =
        lingo::llm::Transcript::load(&dir.join("panda_pick_and_place.transcript.json")).unwrap();
    assert_eq!(t.outcomes.len(), 1);
    assert_eq!(t.outcomes[0].repair_rounds, 1);
    assert_eq!(
        t.outcomes[0].program_sha256,
        lingo::llm::chat::sha256_hex(program.as_bytes())
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn generate_reward_two_stage_coder_only_and_baseline() {
    let dir = temp_dir("gen-reward");
    for (extra, file) in [
        (vec![], "sit_down.rhai"),
        (
            vec!["--coder-only", "--out", "coder_only.rhai"],
            "coder_only.rhai",
        ),
        (
            vec!["--baseline", "--out", "baseline.rhai"],
            "baseline.rhai",
        ),
    ] {
        let out = lingo()
            .args([
                "generate",
                "reward",
                "--robot",
                "quadruped",
                "--instruction",
                "Sit down",
            ])
            .args(&extra)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(dir.join(file).exists());
        assert!(dir.join(file.replace(".rhai", ".transcript.json")).exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn generate_without_a_recording_explains_how_to_use_a_model() {
    let dir = temp_dir("gen-missing");
    let out = lingo()
        .args([
            "generate",
            "reward",
            "--robot",
            "manipulator",
            "--instruction",
            "Juggle three apples",
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("no recorded response matches this request"),
        "{stderr}"
    );
    assert!(stderr.contains("OPENAI_BASE_URL"), "{stderr}");
    assert!(!dir.join("juggle_three_apples.rhai").exists());
    assert!(
        dir.join("juggle_three_apples.failed.transcript.json")
            .exists(),
        "the audit trail is kept, named as a failed run's"
    );
    let out = lingo()
        .args(["generate", "controller", "--env", "PandaFly"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("unknown env `PandaFly`; known: PandaPickAndPlace"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `lingo ARGS` in `dir` with `input` on its standard input.
fn chat(dir: &Path, args: &[&str], input: &[u8]) -> std::process::Output {
    let mut child = lingo()
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

/// A terminal session driven through stdin: the interactive drawer
/// sequence, a blank line, an instruction nothing was recorded for (the
/// session goes on), and `/quit`.
#[test]
fn chat_is_driven_through_stdin() {
    let dir = temp_dir("chat");
    let out = chat(&dir, &["chat", "--robot", "manipulator"], b"Open the drawer\nPut the apple in the drawer\n\nDance\nRelease the apple and move the hand back\nClose the drawer\n/quit\nnever read\n");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(1),
        "one turn failed\n{stdout}\n{stderr}"
    );
    for (n, instruction) in [
        "Open the drawer",
        "Put the apple in the drawer",
        "Dance",
        "Release the apple and move the hand back",
        "Close the drawer",
    ]
    .iter()
    .enumerate()
    {
        assert!(
            stdout.contains(&format!("## turn {}: {instruction}", n + 1)),
            "{stdout}"
        );
    }
    assert_eq!(stdout.matches("```rhai").count(), 4, "{stdout}");
    assert!(
        stdout.contains("set_joint_fraction_reward(\"drawer\", 0.0);"),
        "{stdout}"
    );
    assert!(stdout.contains("plan 2: 4.0 s with"), "{stdout}");
    // The failed turn's error is a diagnostic: on stderr.
    assert!(
        stderr.contains("(the session continues; the failed turn is forgotten)"),
        "{stderr}"
    );
    assert!(!stdout.contains("error:"), "{stdout}");
    assert!(!stdout.contains("never read"));
    assert!(stderr.contains("5 turn(s), 1 failed"), "{stderr}");
    let t = lingo::llm::Transcript::load(&dir.join("chat_manipulator.transcript.json")).unwrap();
    assert_eq!(t.outcomes.len(), 4);
    assert!(t.outcomes.iter().all(|o| o.ok));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn chat_keeps_context_across_turns() {
    let dir = temp_dir("chat-quadruped");
    let out = chat(
        &dir,
        &["chat", "--robot", "quadruped", "--transcript", "paw.json"],
        b"Lift front right paw\nHigher\n",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("set_feet_pos_parameters(\"front_right\", 0.2, (), ());"),
        "{stdout}"
    );
    let t = lingo::llm::Transcript::load(&dir.join("paw.json")).unwrap();
    // The second turn's descriptor request carries the first turn.
    let second = t
        .exchanges
        .iter()
        .filter(|e| e.stage == "descriptor")
        .nth(1)
        .unwrap();
    assert!(second
        .messages
        .iter()
        .any(|m| m.content == "Lift front right paw"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn grammar_command_prints_the_committed_grammars() {
    for (format, ext) in [("lark", "lark"), ("gbnf", "gbnf")] {
        let out = lingo()
            .args(["grammar", "--schema", "panda-push", "--format", format])
            .output()
            .unwrap();
        assert!(out.status.success());
        let committed = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("grammar/panda-push.{ext}")),
        )
        .unwrap();
        assert_eq!(String::from_utf8_lossy(&out.stdout), committed);
    }
}

/// A server that cannot be reached is a failure of the work (exit 3), not
/// of the command line (2); the transcript is still written.
#[test]
fn an_unreachable_server_exits_with_the_failure_status() {
    let dir = temp_dir("gen-unreachable");
    // Port 9 (discard) refuses connections on a machine without the service.
    std::fs::write(
        dir.join("llm.toml"),
        "[llm]\nbase_url = \"http://127.0.0.1:9/v1\"\nmodel = \"m\"\nmax_retries = 0\ntimeout_secs = 5\n",
    )
    .unwrap();
    let generate = |config: &str| {
        lingo()
            .args([
                "generate",
                "controller",
                "--env",
                "PandaReach",
                "--config",
                config,
            ])
            .current_dir(&dir)
            .output()
            .unwrap()
    };
    let out = generate("llm.toml");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("127.0.0.1:9"), "{stderr}");
    // A config the endpoint cannot use is the command line's fault.
    std::fs::write(
        dir.join("bad.toml"),
        "[llm]\nbase_url = \"ftp://h\"\nmodel = \"m\"\n",
    )
    .unwrap();
    let out = generate("bad.toml");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("must start with http://"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn generate_never_replaces_a_program_without_force_and_a_failed_run_keeps_the_good_one() {
    let dir = temp_dir("gen-force");
    let run = |extra: &[&str]| {
        lingo()
            .args([
                "generate",
                "reward",
                "--robot",
                "quadruped",
                "--out",
                "pose.rhai",
            ])
            .args(extra)
            .current_dir(&dir)
            .output()
            .unwrap()
    };
    let first = run(&["--instruction", "Sit down"]);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let program = std::fs::read_to_string(dir.join("pose.rhai")).unwrap();
    let transcript = std::fs::read_to_string(dir.join("pose.transcript.json")).unwrap();

    let again = run(&["--instruction", "Sit down"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("pass --force"));

    // No recording answers this instruction: the run fails, its transcript
    // goes beside, and the good pair is left as it was.
    let failed = run(&["--instruction", "Juggle three balls", "--force"]);
    assert_ne!(failed.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert!(stderr.contains("the closest:\n  quadruped: "), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(dir.join("pose.rhai")).unwrap(),
        program
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("pose.transcript.json")).unwrap(),
        transcript
    );
    assert!(dir.join("pose.failed.transcript.json").is_file());

    let forced = run(&["--instruction", "Sit down", "--force"]);
    assert!(forced.status.success());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--simulate`: each turn's plans run on the robot in real time, the
/// second turn going on from where the first left it.
#[test]
fn chat_simulates_each_turn_in_real_time() {
    let dir = temp_dir("chat-simulate");
    let sheets = dir.join("sheets");
    let out = chat(
        &dir,
        &[
            "chat",
            "--robot",
            "quadruped",
            "--simulate",
            "--contact-sheets",
            &sheets.display().to_string(),
        ],
        b"Lift front right paw\nHigher\n",
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        stdout
            .matches("in real time (")
            .filter(|_| stdout.contains("planning iterations per simulated second"))
            .count(),
        2,
        "{stdout}"
    );
    assert_eq!(stdout.matches("now: torso_x").count(), 2, "{stdout}");
    // One contact sheet per turn, or a note saying why there is none.
    let stderr = String::from_utf8_lossy(&out.stderr);
    for turn in [1, 2] {
        assert!(
            sheets.join(format!("turn-{turn}.png")).is_file()
                || stderr.contains(&format!("no contact sheet for turn {turn}")),
            "{stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
