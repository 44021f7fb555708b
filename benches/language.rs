//! One call of a ~30-line pick-and-place controller, four ways, in one run:
//! lingo's compiled closures, Rhai's tree-walking evaluator on a
//! pre-compiled AST, Rhai's bytecode VM (rhai's `grain` feature) on the
//! same AST lowered once, and the same logic as plain Rust. Prints ns/call
//! and the ratios.
//!
//! Run: `cargo bench --bench language`
//!
//! A hand-written harness rather than criterion: the figures that matter
//! are ratios between implementations measured in the same process, which
//! this prints directly (median of repeated batches, inputs varied every
//! call so nothing is hoisted).

use std::hint::black_box;
use std::time::Instant;

use lingo::runtime::reference::ReferenceController;
use lingo::runtime::{Controller, Inputs};

const PROGRAM: &str = r#"
fn controller(gripper_position, gripper_speed, gripper_finger_distance, object_position, target_position) {
    let out = zeros(4);
    let rel = object_position - gripper_position;
    let rel_xy = norm([rel.x, rel.y, 0.0]);
    let to_target = target_position - object_position;
    let in_hand = gripper_finger_distance < 0.04 && norm(rel) < 0.02;
    if norm(gripper_speed) > 0.5 {
        out[3] = 0.0;
    } else if in_hand && norm(to_target) < 0.01 {
        out[3] = -0.05;
    } else if in_hand && to_target.z > 0.02 && gripper_position.z < object_position.z + 0.005 {
        out.z = 0.05;
        out[3] = -0.05;
    } else if in_hand {
        out.xyz = clip(to_target, -0.05, 0.05);
        out[3] = -0.05;
    } else if norm(rel) < 0.015 && gripper_finger_distance > 0.04 {
        out[3] = -0.05;
    } else if rel_xy < 0.01 && gripper_finger_distance >= 0.06 {
        out.xyz = clip(rel, -0.05, 0.05);
        out[3] = 0.05;
    } else if rel_xy < 0.01 {
        out[3] = 0.05;
    } else {
        let hover = object_position + [0.0, 0.0, 0.06];
        out.xyz = clip(hover - gripper_position, -0.05, 0.05);
        out[3] = 0.05;
    }
    out
}
"#;

/// The same controller written directly in Rust.
#[inline(never)]
fn plain_rust(g: [f64; 3], gs: [f64; 3], fingers: f64, o: [f64; 3], t: [f64; 3]) -> [f64; 4] {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let norm = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let clip3 = |a: [f64; 3]| a.map(|x| x.clamp(-0.05, 0.05));
    let mut out = [0.0; 4];
    let rel = sub(o, g);
    let rel_xy = norm([rel[0], rel[1], 0.0]);
    let to_target = sub(t, o);
    let in_hand = fingers < 0.04 && norm(rel) < 0.02;
    let set_xyz = |v: [f64; 3], out: &mut [f64; 4]| out[..3].copy_from_slice(&v);
    if norm(gs) > 0.5 {
        out[3] = 0.0;
    } else if in_hand && norm(to_target) < 0.01 {
        out[3] = -0.05;
    } else if in_hand && to_target[2] > 0.02 && g[2] < o[2] + 0.005 {
        out[2] = 0.05;
        out[3] = -0.05;
    } else if in_hand {
        set_xyz(clip3(to_target), &mut out);
        out[3] = -0.05;
    } else if norm(rel) < 0.015 && fingers > 0.04 {
        out[3] = -0.05;
    } else if rel_xy < 0.01 && fingers >= 0.06 {
        set_xyz(clip3(rel), &mut out);
        out[3] = 0.05;
    } else if rel_xy < 0.01 {
        out[3] = 0.05;
    } else {
        set_xyz(clip3(sub([o[0], o[1], o[2] + 0.06], g)), &mut out);
        out[3] = 0.05;
    }
    out
}

/// Median ns per call of `f` over `batches` batches of `n` calls.
fn time(n: usize, batches: usize, mut f: impl FnMut(usize)) -> f64 {
    for i in 0..n / 10 {
        f(i);
    }
    let mut samples: Vec<f64> = (0..batches)
        .map(|_| {
            let start = Instant::now();
            for i in 0..n {
                f(i);
            }
            start.elapsed().as_nanos() as f64 / n as f64
        })
        .collect();
    samples.sort_by(|a, b| a.total_cmp(b));
    samples[batches / 2]
}

/// A handful of states that visit different branches.
fn states() -> Vec<Vec<f64>> {
    (0..16)
        .map(|k| {
            let s = k as f64 * 0.013;
            let g = [0.02 + s, -0.01, 0.1 - s * 0.5];
            let gs = [0.0, 0.01 * s, 0.0];
            let fingers = if k % 3 == 0 { 0.03 } else { 0.07 };
            let o = [0.02 + s * (k % 2) as f64, -0.01 + 0.001 * k as f64, 0.02];
            let t = [0.1, 0.1 - s, 0.15];
            [&g[..], &gs, &[fingers], &o, &t].concat()
        })
        .collect()
}

fn main() {
    let schema = lingo::envs::schema("panda-pick-and-place").unwrap();
    let mut compiled = Controller::compile(PROGRAM, &schema).expect("valid");
    let reference = ReferenceController::new(PROGRAM, &schema).expect("valid");
    // Layout: gripper_position, gripper_speed, finger, object_position,
    // object_speed, object_orientation, object_rotational_speed, target.
    let flat: Vec<Vec<f64>> = states()
        .into_iter()
        .map(|s| {
            let mut inputs = Inputs::for_schema(&schema);
            inputs.set("gripper_position", &s[0..3]).unwrap();
            inputs.set("gripper_speed", &s[3..6]).unwrap();
            inputs.set_scalar("gripper_finger_distance", s[6]).unwrap();
            inputs.set("object_position", &s[7..10]).unwrap();
            inputs.set("target_position", &s[10..13]).unwrap();
            inputs.as_slice().to_vec()
        })
        .collect();
    let inputs: Vec<Inputs> = flat
        .iter()
        .map(|f| {
            let mut i = Inputs::for_schema(&schema);
            i.as_mut_slice().copy_from_slice(f);
            i
        })
        .collect();
    let raw = states();

    // Rhai's bytecode VM: the same engine (lingo's builtins and the
    // sandbox's limits), the same AST, lowered to bytecode once.
    let (engine, ast, entry, _) = reference.prepared(&inputs[0]);
    let bytecode = rhai::grain::Compiler::new().compile(ast);
    let entry = entry.to_string();
    let mut vm = rhai::grain::Vm::new(engine);
    let mut vm_call = |i: &Inputs| -> Vec<f64> {
        let (_, _, _, args) = reference.prepared(i);
        let out: rhai::Array = vm
            .call_fn_with_options(
                rhai::CallFnOptions::new().eval_ast(false),
                &mut rhai::Scope::new(),
                &bytecode,
                &entry,
                args,
            )
            .expect("the VM runs the controller");
        out.iter().map(|v| v.as_float().expect("a float")).collect()
    };

    // The four must agree before they are timed.
    for (f, s) in flat.iter().zip(&raw) {
        let mut out = [0.0; 4];
        compiled.act_flat(f, &mut out).unwrap();
        let r = plain_rust(
            s[0..3].try_into().unwrap(),
            s[3..6].try_into().unwrap(),
            s[6],
            s[7..10].try_into().unwrap(),
            s[10..13].try_into().unwrap(),
        );
        let mut i = Inputs::for_schema(&schema);
        i.as_mut_slice().copy_from_slice(f);
        assert_eq!(out.to_vec(), reference.call(&i).unwrap());
        assert_eq!(out.to_vec(), vm_call(&i));
        assert_eq!(out, r);
    }

    let n = raw.len();
    let mut out = [0.0; 4];
    // Rounds interleave the three so each round's ratios compare runs made
    // under the same machine conditions; medians are reported.
    let (mut plain, mut fast, mut slow, mut vm_times) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..11 {
        plain.push(time(400_000, 3, |i| {
            let s = &raw[i % n];
            black_box(plain_rust(
                black_box(s[0..3].try_into().unwrap()),
                black_box(s[3..6].try_into().unwrap()),
                black_box(s[6]),
                black_box(s[7..10].try_into().unwrap()),
                black_box(s[10..13].try_into().unwrap()),
            ));
        }));
        fast.push(time(100_000, 3, |i| {
            compiled
                .act_flat(black_box(&flat[i % n]), &mut out)
                .unwrap();
            black_box(&out);
        }));
        slow.push(time(1_000, 3, |i| {
            black_box(reference.call(black_box(&inputs[i % n])).unwrap());
        }));
        vm_times.push(time(1_000, 3, |i| {
            black_box(vm_call(black_box(&inputs[i % n])));
        }));
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(|a, b| a.total_cmp(b));
        v[v.len() / 2]
    };
    let ratio_fast: Vec<f64> = fast.iter().zip(&plain).map(|(a, b)| a / b).collect();
    let ratio_slow: Vec<f64> = slow.iter().zip(&fast).map(|(a, b)| a / b).collect();
    let ratio_vm: Vec<f64> = vm_times.iter().zip(&fast).map(|(a, b)| a / b).collect();
    let ratio_vm_tree: Vec<f64> = slow.iter().zip(&vm_times).map(|(a, b)| a / b).collect();
    let (t_plain, t_compiled, t_rhai, t_vm) =
        (median(plain), median(fast), median(slow), median(vm_times));
    let (r_fast, r_slow, r_vm, r_tree) = (
        median(ratio_fast),
        median(ratio_slow),
        median(ratio_vm),
        median(ratio_vm_tree),
    );

    println!("pick-and-place controller, one call (medians over 11 interleaved rounds):");
    println!("  plain Rust          {t_plain:>10.1} ns/call");
    println!("  lingo compiled      {t_compiled:>10.1} ns/call   {r_fast:>6.2}x plain Rust (target <= 5x)");
    println!("  Rhai evaluator      {t_rhai:>10.1} ns/call   {r_slow:>6.0}x lingo compiled (target >= 100x)");
    println!(
        "  Rhai bytecode VM    {t_vm:>10.1} ns/call   {r_vm:>6.0}x lingo compiled (target >= 50x); the evaluator takes {r_tree:.2}x the VM's time ({} AST fragments left to the evaluator)",
        bytecode.residual_count()
    );

    second_wall(&schema);
}

/// A controller that spends its time in loops, as LLM controllers that
/// smooth or search do: what the run-time operation charge costs there,
/// compiled with and without it, interleaved in the same run.
const LOOPS: &str = r#"
fn controller(gripper_position, object_position, target_position) {
    let out = zeros(4);
    let d = object_position - gripper_position;
    let best = 1e9;
    for k in 0..16 {
        let t = k * 0.0625;
        let p = gripper_position + d * t;
        let e = norm(target_position - p);
        if e < best { best = e; }
    }
    for i in 0..3 {
        out[i] = clip(d[i] * 10.0, -0.05, 0.05);
    }
    out[3] = min(best, 0.05);
    out
}
"#;

fn second_wall(schema: &lingo::lang::schema::Schema) {
    use lingo::lang::compile::{compile_with, Options};
    let program = lingo::lang::check_source(LOOPS, schema)
        .program
        .expect("valid");
    let walled = compile_with(&program, schema, Options { charge_loops: true }).expect("compiles");
    let open = compile_with(
        &program,
        schema,
        Options {
            charge_loops: false,
        },
    )
    .expect("compiles");
    let (mut fw, mut fo) = (walled.new_frame(), open.new_frame());
    let (mut on, mut off) = (Vec::new(), Vec::new());
    for _ in 0..11 {
        on.push(time(100_000, 3, |_| {
            walled.run(black_box(&mut fw)).unwrap();
        }));
        off.push(time(100_000, 3, |_| {
            open.run(black_box(&mut fo)).unwrap();
        }));
    }
    let ratio: Vec<f64> = on.iter().zip(&off).map(|(a, b)| a / b).collect();
    let median = |mut v: Vec<f64>| {
        v.sort_by(|a, b| a.total_cmp(b));
        v[v.len() / 2]
    };
    println!("loop-heavy controller (19 loop trips a call), the second wall (medians over 11 interleaved rounds):");
    println!("  without the charge  {:>10.1} ns/call", median(off));
    println!(
        "  with the charge     {:>10.1} ns/call   {:>6.3}x without",
        median(on),
        median(ratio)
    );
}
