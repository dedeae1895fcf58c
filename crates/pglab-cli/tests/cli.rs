//! The command line's formats and errors (SPEC 8), checked against independent values.
#![allow(clippy::unwrap_used, missing_docs)]

use std::process::{Command, Output};

use serde_json::Value;

fn pglab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pglab"))
        .args(args)
        .output()
        .unwrap()
}

fn lines(out: &Output) -> Vec<Value> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// A usage error: exit 2, nothing on stdout, one line on stderr that mentions `needle`.
fn assert_usage_error(args: &[&str], needle: &str) {
    let out = pglab(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
}

fn shape_25x4(v: &Value) -> Vec<f64> {
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 25);
    rows.iter()
        .flat_map(|r| {
            let r = r.as_array().unwrap();
            assert_eq!(r.len(), 4);
            r.iter().map(|x| x.as_f64().unwrap()).collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn world_prints_the_classic_world() {
    let v = &lines(&pglab(&["world"]))[0];
    assert_eq!(v["rows"], 5);
    assert_eq!(v["cols"], 5);
    assert_eq!(v["start"], serde_json::json!([4, 0]));
    assert_eq!(v["goal"], serde_json::json!([0, 4]));
    assert_eq!(v["trap"], serde_json::json!([1, 3]));
    assert_eq!(v["gamma"], 0.9);
    assert_eq!(v["walls"], serde_json::json!([]));
    let opt = v["optimal_return"].as_f64().unwrap();
    assert!((opt - 0.9f64.powi(7)).abs() < 1e-12);
}

#[test]
fn run_prints_one_record_per_step() {
    let rows = lines(&pglab(&[
        "run",
        "--preset",
        "true-gradient",
        "--steps",
        "7",
    ]));
    assert_eq!(rows.len(), 7);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r["step"], k);
        assert_eq!(r["critic"], "true");
        assert!((r["alignment"].as_f64().unwrap() - 1.0).abs() < 1e-12);
        assert!(r["grad_norm"].as_f64().unwrap() > 0.0);
        assert!(r.get("theta").is_none());
    }
    // Step 0 is the uniform policy: J = -0.0511839...
    assert!((rows[0]["return"].as_f64().unwrap() + 0.0511839).abs() < 5e-8);
    assert!(rows[6]["return"].as_f64().unwrap() > rows[0]["return"].as_f64().unwrap());
}

#[test]
fn trace_carries_theta_grad_and_estimate() {
    let rows = lines(&pglab(&[
        "run",
        "--preset",
        "reinforce",
        "--steps",
        "3",
        "--trace",
        "--alpha",
        "2",
    ]));
    assert_eq!(rows.len(), 3);
    let t0 = shape_25x4(&rows[0]["theta"]);
    assert!(t0.iter().all(|&x| x == 0.0), "theta_0 = 0");
    let g0 = shape_25x4(&rows[0]["grad"]);
    let e0 = shape_25x4(&rows[0]["estimate"]);
    let t1 = shape_25x4(&rows[1]["theta"]);
    // theta_1 = theta_0 + alpha * estimate_0, with the overridden alpha.
    for i in 0..100 {
        assert!((t1[i] - (t0[i] + 2.0 * e0[i])).abs() < 1e-12);
    }
    // The reported alignment is the cosine of estimate and grad.
    let dot: f64 = g0.iter().zip(&e0).map(|(a, b)| a * b).sum();
    let n = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let cos = dot / (n(&g0) * n(&e0));
    assert!((rows[0]["alignment"].as_f64().unwrap() - cos).abs() < 1e-12);
    assert!((rows[0]["grad_norm"].as_f64().unwrap() - n(&g0)).abs() < 1e-12);
}

#[test]
fn flags_override_the_preset_and_seeds_fix_runs() {
    let a = pglab(&[
        "run",
        "--preset",
        "incompatible-critic",
        "--critic",
        "compatible",
        "--steps",
        "3",
    ]);
    for r in lines(&a) {
        assert_eq!(r["critic"], "compatible");
        assert!((r["alignment"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    }
    let run = |seed: &str| {
        pglab(&[
            "run",
            "--preset",
            "reinforce",
            "--steps",
            "20",
            "--seed",
            seed,
        ])
        .stdout
    };
    assert_eq!(run("5"), run("5"));
    assert_ne!(run("5"), run("6"));
}

#[test]
fn estimate_with_theta_seed_prints_theta_then_samples() {
    let rows = lines(&pglab(&[
        "estimate",
        "--critic",
        "sampled",
        "--episodes",
        "2",
        "--samples",
        "4",
        "--theta-seed",
        "3",
    ]));
    assert_eq!(rows.len(), 5);
    let theta = shape_25x4(&rows[0]["theta"]);
    // N(0, 1) draws: a sample of 100 has mean near 0 and variance near 1.
    let mean = theta.iter().sum::<f64>() / 100.0;
    let var = theta.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 99.0;
    assert!(
        mean.abs() < 0.4 && (0.6..1.5).contains(&var),
        "mean {mean}, var {var}"
    );
    let samples: Vec<Vec<f64>> = rows[1..].iter().map(shape_25x4).collect();
    assert_ne!(samples[0], samples[1], "independent samples differ");
}

#[test]
fn estimate_reads_a_theta_file_and_compatible_equals_true() {
    let dir = std::env::temp_dir().join(format!("pglab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("theta.json");
    let theta: Vec<Vec<f64>> = (0..25)
        .map(|s| (0..4).map(|a| ((s * 4 + a) as f64 * 0.37).sin()).collect())
        .collect();
    std::fs::write(&path, serde_json::to_string(&theta).unwrap()).unwrap();
    let p = path.to_str().unwrap();
    let t = lines(&pglab(&[
        "estimate",
        "--critic",
        "true",
        "--samples",
        "1",
        "--theta",
        p,
    ]));
    let c = lines(&pglab(&[
        "estimate",
        "--critic",
        "compatible",
        "--samples",
        "2",
        "--theta",
        p,
    ]));
    assert_eq!(t.len(), 1);
    assert_eq!(c.len(), 2);
    let (gt, gc) = (shape_25x4(&t[0]), shape_25x4(&c[0]));
    let scale = gt.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for i in 0..100 {
        assert!((gt[i] - gc[i]).abs() <= 1e-9 * scale);
    }
    // A file of the wrong shape, or not JSON at all, is a usage error naming the flag.
    for bad in ["[[1,2,3,4]]", "not json"] {
        std::fs::write(&path, bad).unwrap();
        let args = [
            "estimate",
            "--critic",
            "true",
            "--samples",
            "1",
            "--theta",
            p,
        ];
        assert_usage_error(&args, "--theta");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_one_line_exit_2_and_no_stdout() {
    // (arguments after `run --preset true-gradient`, the flag the message must name)
    let run_cases: &[(&[&str], &str)] = &[
        (&["--steps", "x"], "--steps"),
        (&["--alpha", "-1"], "--alpha"),
        (&["--alpha", "nan"], "--alpha"),
        (&["--critic", "greedy"], "--critic"),
        (&["--baseline", "maybe"], "--baseline"),
        (&["--episodes", "0"], "--episodes"),
        (&["--bogus"], "--bogus"),
    ];
    for (extra, flag) in run_cases {
        let mut args = vec!["run", "--preset", "true-gradient"];
        args.extend_from_slice(extra);
        assert_usage_error(&args, flag);
    }
    // (arguments after `estimate --critic true --samples 1`, the flag the message must name)
    let estimate_cases: &[(&[&str], &str)] = &[
        (&[], "--theta"),
        (&["--theta-seed", "1", "--theta", "f"], "--theta"),
        (&["--theta", "/no/such/file"], "--theta"),
    ];
    for (extra, flag) in estimate_cases {
        let mut args = vec!["estimate", "--critic", "true", "--samples", "1"];
        args.extend_from_slice(extra);
        assert_usage_error(&args, flag);
    }
    assert_usage_error(&["run", "--preset", "nope"], "--preset");
    assert_usage_error(&["run"], "--preset");
    assert_usage_error(&["frobnicate"], "frobnicate");
}

#[test]
fn help_explains_each_command_with_an_example() {
    let out = pglab(&["--help"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for cmd in ["world", "run", "estimate"] {
        assert!(
            text.contains(&format!("pglab {cmd}")),
            "no example for {cmd}"
        );
    }
    for cmd in ["run", "estimate"] {
        let out = pglab(&[cmd, "--help"]);
        assert!(out.status.success());
        assert!(String::from_utf8(out.stdout).unwrap().contains("Example"));
    }
}
