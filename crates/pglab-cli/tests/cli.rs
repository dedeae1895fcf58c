//! The command line's formats, replays and errors (SPEC 8, 8b), checked against closed forms,
//! the in-process core and each other.
#![allow(clippy::unwrap_used, missing_docs)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use pglab_core::settings::Schedule;
use pglab_core::{
    Cell, Change, Critic, FeatureSet, Settings, Simulation, Terminal, World, WorldSpec,
};
use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_pglab");

fn pglab(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// `pglab ARGS`, killed (and the test failed) if it has not ended within 20 s: for inputs
/// that would block or read forever if they were opened.
fn pglab_within_deadline(args: &[&str]) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(20) {
            child.kill().unwrap();
            panic!("pglab {args:?} did not end within 20 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn stdout_text(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn lines(out: &Output) -> Vec<Value> {
    stdout_text(out)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// The same lines read by the core's reader (serde_json with float_roundtrip: correctly
/// rounded, for comparing bits).
fn exact_lines(out: &Output) -> Vec<Value> {
    stdout_text(out)
        .lines()
        .map(|l| pglab_core::text::read_json(l, "a line").unwrap())
        .collect()
}

/// Every number of a (nested) JSON array, in order.
fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(x) => vec![x.as_f64().unwrap()],
        Value::Array(items) => items.iter().flat_map(flat).collect(),
        other => panic!("not a number or an array: {other:?}"),
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// A `rows*cols` x 4 array, flattened, checking the shape.
fn grid(v: &Value, cells: usize) -> Vec<f64> {
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), cells);
    rows.iter()
        .flat_map(|r| {
            let r = r.as_array().unwrap();
            assert_eq!(r.len(), 4);
            r.iter().map(f).collect::<Vec<_>>()
        })
        .collect()
}

/// A flat array of `k` numbers.
fn vector(v: &Value, k: usize) -> Vec<f64> {
    let items = v.as_array().unwrap();
    assert_eq!(items.len(), k, "{v}");
    items.iter().map(f).collect()
}

/// A usage error: exit 2, nothing on stdout, one short line on stderr that mentions `needle`.
fn assert_usage_error(args: &[&str], needle: &str) {
    let out = pglab_within_deadline(args);
    let shown: Vec<String> = args.iter().map(|a| clipped(a)).collect();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{shown:?}: {err}");
    assert!(out.stdout.is_empty(), "{shown:?} wrote to stdout");
    assert_eq!(err.trim_end().lines().count(), 1, "{shown:?}: {err}");
    assert!(err.starts_with("pglab: "), "{shown:?}: {err}");
    // At most ~60 characters of the input are quoted; the longest line is the list of the
    // eleven presets an unknown one is refused with.
    assert!(
        err.chars().count() < 360,
        "{shown:?}: the error is {} characters",
        err.chars().count()
    );
    assert!(err.contains(needle), "{shown:?}: '{err}' lacks '{needle}'");
}

fn clipped(s: &str) -> String {
    s.chars().take(80).collect()
}

/// A scratch folder for one test, removed afterwards.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("pglab-cli-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn file(&self, name: &str, text: &str) -> String {
        let path = self.0.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn preset_alpha(name: &str) -> f64 {
    pglab_core::preset(name).unwrap().settings.alpha
}

const CLASSIC_OPTIMUM: f64 = 0.478_296_9; // 0.9^7: seven moves, the goal's +1 on the last
const UNIFORM_CLASSIC: f64 = -0.051_183_9; // J of the uniform policy (SPEC 1)

// ---- world ----

#[test]
fn the_gallery_worlds_run_by_name_and_by_their_link_codes() {
    for name in ["maze", "field"] {
        let v = &lines(&pglab(&["world", "--world", name]))[0];
        assert!(v["rows"].as_u64().unwrap() >= 20, "{name}: {v}");
    }
    // A world's code in a link is the same world as its file: the same run, line for line.
    let scratch = Scratch::new("gallery");
    let maze = &lines(&pglab(&["world", "--world", "maze"]))[0];
    let mut file = maze.as_object().unwrap().clone();
    file.remove("optimal_return");
    let path = scratch.file("maze.json", &serde_json::to_string(&file).unwrap());
    let spec = WorldSpec::from_json(&serde_json::to_string(&file).unwrap()).unwrap();
    let link = format!("world={}&steps=0", pglab_core::world::code::encode(&spec));
    let by_file = pglab(&["run", "--world", &path, "--steps", "3"]);
    let by_link = pglab(&["run", "--link", &link, "--steps", "3"]);
    assert_eq!(lines(&by_file), lines(&by_link));
    assert_eq!(lines(&by_file).len(), 3);
}

#[test]
fn run_with_a_built_in_world_and_no_preset_starts_its_recommended_run() {
    // The cliff with no other flag: the recommended run (the natural gradient, tabular),
    // which covers 90% of the way from J(theta_0) to J* within its 100 default steps.
    let optimum = f(&lines(&pglab(&["world", "--world", "cliff"]))[0]["optimal_return"]);
    let rows = lines(&pglab(&["run", "--world", "cliff"]));
    assert_eq!(rows.len(), 100);
    let (j0, end) = (f(&rows[0]["return"]), f(&rows[99]["return"]));
    assert!((j0 + 110.66).abs() < 0.01, "the uniform walk: {j0}");
    assert!(
        end - j0 >= 0.9 * (optimum - j0),
        "J {end} from {j0} towards {optimum}"
    );
    assert!(rows.iter().all(|r| r["critic"] == "natural"));
    // It is the run its link names (what the page's World menu starts), line for line.
    let link = pglab_core::Recipe::recommended("cliff").unwrap().to_query();
    assert_eq!(link, "world=cliff&critic=natural&alpha=1&steps=0");
    assert_eq!(
        rows,
        lines(&pglab(&["run", "--link", &link, "--steps", "100"]))
    );
    // Flags win over the recommendation; with a preset the preset's settings hold, as they
    // always did: the true gradient at alpha 20 walks into the cliff (-1 - 100) and stays.
    let alpha2 = lines(&pglab(&[
        "run", "--world", "cliff", "--alpha", "2", "--steps", "3",
    ]));
    assert!(alpha2
        .iter()
        .all(|r| r["step_size"] == 2.0 && r["critic"] == "natural"));
    let preset = lines(&pglab(&[
        "run",
        "--preset",
        "true-gradient",
        "--world",
        "cliff",
    ]));
    assert!(preset
        .iter()
        .all(|r| r["critic"] == "true" && r["step_size"] == 20.0));
    assert!(
        (f(&preset[99]["return"]) + 101.0).abs() < 1e-6,
        "{}",
        preset[99]
    );
    // A world file, even the cliff's own, keeps the default preset's settings.
    let scratch = Scratch::new("recommended");
    let path = scratch.file(
        "cliff.json",
        &pglab_core::settings::gallery::cliff().to_json(),
    );
    let by_file = lines(&pglab(&["run", "--world", &path, "--steps", "2"]));
    assert!(by_file.iter().all(|r| r["critic"] == "true"));
}

#[test]
fn world_prints_the_file_format_and_the_optimal_return() {
    let scratch = Scratch::new("world");
    // 1 x 5, gamma 0.5, +8 at the far end: four moves right, paid on the fourth: 0.5^3 * 8 = 1.
    let line = scratch.file(
        "line.json",
        r#"{"rows": 1, "cols": 5, "start": [0, 0], "gamma": 0.5,
            "terminals": [{"at": [0, 4], "reward": 8, "name": "far end"}]}"#,
    );
    // 3 x 3 with a wall across (1, 0) and (1, 1): right, right, up, up to the goal: 0.9^3.
    let walled = scratch.file(
        "walled.json",
        r#"{"rows": 3, "cols": 3, "start": [2, 0], "gamma": 0.9, "step_reward": 0,
            "terminals": [{"at": [0, 2], "reward": 1, "name": "goal"}],
            "walls": [[1, 0], [1, 1]], "swapped": []}"#,
    );
    // (arguments, J*, rows, cols)
    let cases: &[(&[&str], f64, u64, u64)] = &[
        (&["world"], CLASSIC_OPTIMUM, 5, 5),
        (&["world", "--world", "classic"], CLASSIC_OPTIMUM, 5, 5),
        // Right; left in the swapped cell moves right; right: three moves at -1.
        (&["world", "--world", "corridor"], -3.0, 1, 4),
        (&["world", "--world", &line], 1.0, 1, 5),
        (&["world", "--world", &walled], 0.729, 3, 3),
        // The cliff walk: 13 moves at -1 along the edge; four rooms: 20 moves, 0.99^19.
        (&["world", "--world", "cliff"], -13.0, 4, 12),
        (
            &["world", "--world", "four-rooms"],
            0.99f64.powi(19),
            11,
            11,
        ),
    ];
    for (args, optimum, rows, cols) in cases {
        let out = pglab(args);
        let v = &lines(&out)[0];
        assert!(
            (f(&v["optimal_return"]) - optimum).abs() < 1e-9,
            "{args:?}: {v}"
        );
        assert_eq!(
            (v["rows"].as_u64(), v["cols"].as_u64()),
            (Some(*rows), Some(*cols))
        );
        // Without optimal_return the line is a world file: every key written, and it reads back.
        let mut file = v.as_object().unwrap().clone();
        file.remove("optimal_return");
        let keys: Vec<&str> = file.keys().map(String::as_str).collect();
        let mut expected = [
            "cols",
            "gamma",
            "rows",
            "start",
            "step_reward",
            "swapped",
            "terminals",
            "walls",
        ];
        expected.sort_unstable();
        let mut keys_sorted = keys.clone();
        keys_sorted.sort_unstable();
        assert_eq!(keys_sorted, expected, "{args:?}");
        let text = serde_json::to_string(&file).unwrap();
        WorldSpec::from_json(&text).unwrap();
    }
    let corridor = &lines(&pglab(&["world", "--world", "corridor"]))[0];
    assert_eq!(corridor["swapped"], serde_json::json!([[0, 1]]));
    assert_eq!(corridor["gamma"], 1.0);
    assert_eq!(corridor["step_reward"], -1.0);
    assert_eq!(
        corridor["terminals"],
        serde_json::json!([{"at": [0, 3], "reward": 0, "name": "goal"}])
    );
    let classic = &lines(&pglab(&["world"]))[0];
    assert_eq!(classic["start"], serde_json::json!([4, 0]));
    assert_eq!(
        classic["terminals"],
        serde_json::json!([
            {"at": [0, 4], "reward": 1, "name": "goal"},
            {"at": [1, 3], "reward": -1, "name": "trap"}
        ])
    );
}

// ---- run ----

#[test]
fn run_prints_one_record_per_step_with_every_field() {
    // No preset: the true gradient on the classic world, 100 steps by default.
    let rows = lines(&pglab(&["run"]));
    assert_eq!(rows.len(), 100);
    for (k, r) in rows.iter().enumerate() {
        let keys: Vec<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
        let mut keys = keys.clone();
        keys.sort_unstable();
        assert_eq!(
            keys,
            [
                "alignment",
                "critic",
                "critic_error",
                "grad_norm",
                "return",
                "step",
                "step_size"
            ]
        );
        assert_eq!(r["step"], k);
        assert_eq!(r["critic"], "true");
        assert!(r["critic_error"].is_null());
        assert_eq!(r["step_size"], 20.0);
        assert!((f(&r["alignment"]) - 1.0).abs() < 1e-12);
        assert!(f(&r["grad_norm"]) > 0.0);
    }
    assert!((f(&rows[0]["return"]) - UNIFORM_CLASSIC).abs() < 5e-8);
    assert!(f(&rows[99]["return"]) > f(&rows[0]["return"]));
    assert_eq!(
        pglab(&["run", "--preset", "true-gradient", "--steps", "4"]).stdout,
        pglab(&["run", "--steps", "4"]).stdout,
        "the default preset is true-gradient"
    );
    assert!(pglab(&["run", "--steps", "0"]).stdout.is_empty());
}

#[test]
fn a_learner_run_prints_the_exact_return_of_its_epsilon_greedy_policy() {
    for learner in ["sarsa", "q-learning"] {
        let rows = lines(&pglab(&[
            "run",
            "--learner",
            learner,
            "--steps",
            "30",
            "--trace",
        ]));
        assert_eq!(rows.len(), 30);
        // w = 0: every action ties, so the epsilon-greedy policy is uniform (the closed form).
        assert!((f(&rows[0]["return"]) - UNIFORM_CLASSIC).abs() < 5e-8);
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(r["step"], k);
            assert_eq!(r["critic"], learner);
            assert_eq!(r["step_size"], 0.1, "the learner's own default step size");
            // No gradient: an epsilon-greedy policy is not a differentiable function of w.
            assert!(r["alignment"].is_null() && r["grad_norm"].is_null());
            // Each live cell's row is epsilon-greedy: 0.025 or above on every move, summing
            // to 1 (the goal and the trap print zeros).
            let pi = grid(&r["policy"], 25);
            for row in pi.chunks(4).filter(|row| row.iter().any(|&p| p != 0.0)) {
                assert!(
                    row.iter().all(|&p| p >= 0.025 - 1e-15),
                    "{learner} step {k}"
                );
                assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            }
        }
        // Learning moves w away from 0 and the return with it.
        assert_ne!(rows[29]["theta"], rows[0]["theta"]);
    }
    assert_usage_error(
        &["run", "--learner", "sarsa", "--epsilon", "2"],
        "--epsilon",
    );
    assert_usage_error(&["run", "--learner", "td"], "--learner");
}

type Check = fn(&[Value]);

#[test]
fn every_run_flag_does_what_it_says() {
    // (flags after `run --steps 6`, what the lines must show)
    let cases: &[(&[&str], Check)] = &[
        (&["--critic", "compatible"], |rows| {
            for r in rows {
                assert_eq!(r["critic"], "compatible");
                // Tabular compatible features span every advantage: the critic is A itself.
                assert!(f(&r["critic_error"]) < 1e-6, "{r}");
                assert!((f(&r["alignment"]) - 1.0).abs() < 1e-9);
            }
        }),
        (&["--critic", "incompatible"], |rows| {
            assert!(rows.iter().all(|r| f(&r["critic_error"]) > 1e-3));
            assert!(rows.iter().any(|r| f(&r["alignment"]) < 0.999));
        }),
        // Uncentred tabular features also span Q: the incompatible critic becomes exact.
        (
            &["--critic", "incompatible", "--critic-features", "tabular"],
            |rows| {
                for r in rows {
                    assert!(f(&r["critic_error"]) < 1e-6, "{r}");
                    assert!((f(&r["alignment"]) - 1.0).abs() < 1e-9);
                }
            },
        ),
        // The unweighted fit equals the compatible one at the uniform policy, not after.
        (
            &["--critic", "unweighted", "--features", "rowcol"],
            |rows| {
                assert!((f(&rows[0]["alignment"]) - 1.0).abs() < 1e-9);
                assert!(f(&rows[5]["alignment"]) < 1.0 - 1e-9, "{}", rows[5]);
            },
        ),
        (
            &[
                "--critic",
                "natural",
                "--features",
                "rowcol",
                "--alpha",
                "1",
            ],
            |rows| {
                for r in rows {
                    assert_eq!(r["critic"], "natural");
                    assert!(f(&r["critic_error"]) > 0.0);
                    assert!(f(&r["alignment"]) > 0.0, "the natural gradient ascends");
                }
            },
        ),
        (&["--alpha", "2.5"], |rows| {
            assert!(rows.iter().all(|r| r["step_size"] == 2.5));
        }),
        (
            &["--schedule", "shrinking", "--tau", "4", "--alpha", "8"],
            |rows| {
                for (k, r) in rows.iter().enumerate() {
                    assert_eq!(f(&r["step_size"]), 8.0 / (1.0 + k as f64 / 4.0));
                }
            },
        ),
        // One-step episodes from (4, 0) never reach a terminal: every return is 0, and with
        // the baseline off the estimate is zero, so the alignment is undefined and theta stays.
        (
            &["--critic", "sampled", "--horizon", "1", "--baseline", "off"],
            |rows| {
                for r in rows {
                    assert!(r["alignment"].is_null(), "{r}");
                    assert!((f(&r["return"]) - UNIFORM_CLASSIC).abs() < 5e-8);
                }
            },
        ),
        (
            &["--critic", "sampled", "--horizon", "1", "--baseline", "on"],
            |rows| {
                assert!(rows.iter().all(|r| r["alignment"].is_f64()));
            },
        ),
        // J of the uniform policy on the corridor, solved by hand: V1 = -20, V0 = V1 - 4.
        (&["--world", "corridor"], |rows| {
            assert!((f(&rows[0]["return"]) + 24.0).abs() < 1e-9, "{}", rows[0]);
        }),
        (
            &[
                "--world",
                "corridor",
                "--features",
                "aliased",
                "--alpha",
                "0.1",
            ],
            |rows| {
                assert!((f(&rows[0]["return"]) + 24.0).abs() < 1e-9);
                assert!(f(&rows[5]["return"]) > -24.0);
            },
        ),
        // The preset's world and features: the corridor, aliased.
        (&["--preset", "stochastic-optimum"], |rows| {
            assert!((f(&rows[0]["return"]) + 24.0).abs() < 1e-9);
            assert_eq!(f(&rows[0]["step_size"]), preset_alpha("stochastic-optimum"));
        }),
        (&["--preset", "reinforce"], |rows| {
            let alpha = preset_alpha("reinforce");
            assert!(rows
                .iter()
                .all(|r| r["critic"] == "sampled" && f(&r["step_size"]) == alpha));
        }),
    ];
    for (extra, check) in cases {
        let mut args = vec!["run", "--steps", "6"];
        args.extend_from_slice(extra);
        let rows = lines(&pglab(&args));
        assert_eq!(rows.len(), 6, "{args:?}");
        check(&rows);
    }
    let sampled = |seed: &str, k: &str| {
        pglab(&[
            "run",
            "--critic",
            "sampled",
            "--steps",
            "20",
            "--seed",
            seed,
            "--episodes",
            k,
        ])
        .stdout
    };
    assert_eq!(sampled("5", "1"), sampled("5", "1"), "a seed fixes the run");
    assert_ne!(sampled("5", "1"), sampled("6", "1"));
    assert_ne!(sampled("5", "1"), sampled("5", "3"));
}

#[test]
fn trace_layouts_follow_the_features() {
    // (features, K; None for tabular's 25 x 4)
    let cases: &[(&str, Option<usize>)] = &[
        ("tabular", None),
        ("rowcol", Some(40)),
        ("coords", Some(12)),
        ("aliased", Some(4)),
    ];
    for &(features, k) in cases {
        let rows = lines(&pglab(&[
            "run",
            "--features",
            features,
            "--alpha",
            "3",
            "--steps",
            "3",
            "--trace",
        ]));
        assert_eq!(rows.len(), 3);
        let read = |v: &Value| match k {
            Some(k) => vector(v, k),
            None => grid(v, 25),
        };
        for r in &rows {
            for key in ["theta", "grad", "estimate"] {
                read(&r[key]);
            }
            let pi = grid(&r["policy"], 25);
            for s in 0..25 {
                let row = &pi[s * 4..s * 4 + 4];
                if s == 4 || s == 8 {
                    assert!(
                        row.iter().all(|&p| p == 0.0),
                        "{features}: terminal {s}: {row:?}"
                    );
                } else {
                    let sum: f64 = row.iter().sum();
                    assert!(
                        (sum - 1.0).abs() < 1e-12,
                        "{features}: cell {s} sums to {sum}"
                    );
                    assert!(row.iter().all(|&p| p > 0.0));
                }
            }
        }
        let (t0, e0, t1) = (
            read(&rows[0]["theta"]),
            read(&rows[0]["estimate"]),
            read(&rows[1]["theta"]),
        );
        assert!(t0.iter().all(|&x| x == 0.0), "theta_0 = 0");
        // theta_1 = theta_0 + alpha estimate_0; the true critic's estimate is g*.
        for i in 0..t0.len() {
            assert!((t1[i] - (t0[i] + 3.0 * e0[i])).abs() < 1e-12);
        }
        let g0 = read(&rows[0]["grad"]);
        assert_eq!(bits(&g0), bits(&e0), "{features}");
        let norm = g0.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((f(&rows[0]["grad_norm"]) - norm).abs() < 1e-12);
    }
}

#[test]
fn sampled_trace_matches_estimates_at_the_same_theta() {
    let scratch = Scratch::new("k");
    let zero = scratch.file(
        "zero.json",
        &serde_json::to_string(&vec![[0.0; 4]; 25]).unwrap(),
    );
    let run = lines(&pglab(&[
        "run",
        "--critic",
        "sampled",
        "--episodes",
        "2",
        "--seed",
        "9",
        "--steps",
        "1",
        "--trace",
    ]));
    let est = lines(&pglab(&[
        "estimate",
        "--critic",
        "sampled",
        "--episodes",
        "1",
        "--seed",
        "9",
        "--samples",
        "2",
        "--theta",
        &zero,
    ]));
    // K = 2 episodes average the first two single-episode estimates of the same stream.
    let (e1, e2) = (grid(&est[0], 25), grid(&est[1], 25));
    let both = grid(&run[0]["estimate"], 25);
    assert_ne!(e1, e2);
    for i in 0..100 {
        assert!((both[i] - (e1[i] + e2[i]) / 2.0).abs() < 1e-12, "{i}");
    }
}

// ---- replays ----

/// A run on a world of its own with rowcol features, switched mid-run, reset, reseeded.
fn custom_run() -> Simulation {
    let spec = WorldSpec {
        rows: 4,
        cols: 5,
        start: Cell::new(3, 0),
        gamma: 0.95,
        step_reward: -0.01,
        terminals: vec![
            Terminal {
                at: Cell::new(0, 4),
                reward: 1.0,
                name: "goal".into(),
            },
            Terminal {
                at: Cell::new(2, 2),
                reward: -1.0,
                name: "pit".into(),
            },
        ],
        walls: vec![Cell::new(1, 1), Cell::new(1, 2)],
        swapped: vec![Cell::new(2, 4)],
    };
    let settings = Settings {
        critic: Critic::Sampled,
        episodes: 2,
        seed: 11,
        alpha: 5.0,
        ..Settings::default()
    };
    let mut sim = Simulation::new(World::new(spec).unwrap(), FeatureSet::RowCol, settings).unwrap();
    sim.run(7).unwrap();
    sim.set(Change::Critic(Critic::Compatible)).unwrap();
    sim.set(Change::Alpha(3.25)).unwrap();
    sim.run(5).unwrap();
    sim.reset();
    sim.run(4).unwrap();
    sim.new_sample(99).unwrap();
    sim.set(Change::Critic(Critic::Sampled)).unwrap();
    sim.set(Change::Baseline(false)).unwrap();
    sim.run(6).unwrap();
    sim.set(Change::Schedule(Schedule::Shrinking)).unwrap();
    sim.set(Change::Tau(7.5)).unwrap();
    sim.run(3).unwrap();
    sim
}

#[test]
fn a_recipe_replays_to_the_same_bits_and_a_link_prints_the_same_lines() {
    let scratch = Scratch::new("recipe");
    let mut sim = custom_run();
    let recipe = sim.recipe();
    assert_eq!(recipe.steps, 25);
    assert!(recipe.changes.len() >= 7, "{:?}", recipe.changes);
    let path = scratch.file("run.json", &recipe.to_json());
    let out = pglab(&["run", "--recipe", &path, "--steps", "1", "--trace"]);
    assert!(out.stderr.is_empty());
    let rows = exact_lines(&out);
    assert_eq!(rows.len(), 26, "the recipe's 25 steps, then one more");
    // The extra step starts from the replayed state: theta and J to the bit.
    let last = &rows[25];
    assert_eq!(bits(&flat(last.get("theta").unwrap())), bits(sim.theta()));
    assert_eq!(
        flat(last.get("return").unwrap())[0].to_bits(),
        sim.ret().to_bits()
    );
    // ... and takes the step the in-process run takes next.
    let report = sim.step().unwrap();
    assert_eq!(
        bits(&flat(last.get("estimate").unwrap())),
        bits(&report.estimate)
    );
    assert_eq!(bits(&flat(last.get("grad").unwrap())), bits(&report.grad));
    assert_eq!(
        flat(last.get("step_size").unwrap())[0],
        report.record.step_size
    );
    assert_eq!(
        flat(last.get("step").unwrap())[0],
        13.0,
        "13 steps since the reset"
    );
    // The reset came after 12 steps: the 13th line is step 0 again, from theta = 0.
    let line12 = &rows[12];
    assert_eq!(flat(line12.get("step").unwrap()), [0.0]);
    assert!(flat(line12.get("theta").unwrap()).iter().all(|&x| x == 0.0));
    assert_eq!(
        line12.get("critic"),
        Some(&Value::String("compatible".into()))
    );
    // The policy is zero on the walls (6, 7) and the terminals (4, 12), a distribution elsewhere.
    let pi = flat(last.get("policy").unwrap());
    assert_eq!(pi.len(), 80);
    for s in 0..20 {
        let sum: f64 = pi[s * 4..s * 4 + 4].iter().sum();
        let expected = if [4, 6, 7, 12].contains(&s) { 0.0 } else { 1.0 };
        assert!((sum - expected).abs() < 1e-12, "cell {s}: {sum}");
    }

    // The same run as a permalink, in each form a person may paste it.
    let query = recipe.to_query();
    let forms = [
        query.clone(),
        format!("?{query}"),
        format!("https://example.org/pglab/?{query}#how-it-works"),
    ];
    for link in &forms {
        let by_link = pglab(&["run", "--link", link, "--steps", "1", "--trace"]);
        assert!(
            by_link.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&by_link.stderr)
        );
        assert_eq!(by_link.stdout, out.stdout, "--link {link}");
    }
    // Without --steps, the recipe's own steps only; without --trace, the short lines.
    let plain = lines(&pglab(&["run", "--recipe", &path]));
    assert_eq!(plain.len(), 25);
    assert!(plain.iter().all(|r| r.get("theta").is_none()));
}

/// `pglab run --link L` with `args`: a usage error naming `needle`, and `episode --link L`
/// refuses the same link in the same line.
fn assert_link_refused(link: &str, needle: &str) {
    assert_usage_error(&["run", "--link", link], needle);
    assert_usage_error(&["run", "--link", link, "--steps", "1", "--trace"], needle);
    let run = pglab(&["run", "--link", link]);
    let episode = pglab_within_deadline(&["episode", "--link", link]);
    assert_eq!(episode.status.code(), Some(2));
    assert!(episode.stdout.is_empty());
    assert_eq!(episode.stderr, run.stderr, "{link}");
}

/// A reproduction tool must not run a different run: every part of a link that the page would
/// leave out with a notice (and go on) is refused, the first named, the rest counted.
#[test]
fn a_link_with_a_part_that_cannot_be_applied_is_refused_in_one_line() {
    for (link, needle) in [
        // An unknown preset (the page runs the defaults with a notice).
        ("preset=nope&steps=3", "preset=nope"),
        ("preset=nope&steps=3", "true-gradient"),
        // An unknown key.
        (
            "preset=reinforce&steps=3&bogus=1",
            "bogus=1: not a setting of a pglab run",
        ),
        // Bad values, a broken world, bad features, bad steps.
        ("preset=reinforce&steps=3&alpha=-2", "alpha=-2"),
        ("preset=reinforce&steps=3&critic=oracle", "critic=oracle"),
        (
            "preset=reinforce&steps=3&world=%7B%22rows%22%3A0%7D",
            "world",
        ),
        ("preset=reinforce&steps=3&features=hexes", "features=hexes"),
        ("preset=reinforce&steps=2000000", "steps=2000000"),
        ("preset=reinforce&steps=x", "steps=x"),
        // Changes that cannot be read, out of order, after the last step.
        ("preset=reinforce&steps=3&changes=2:frob=1", "frob"),
        ("preset=reinforce&steps=3&changes=2:alpha=-1", "2:alpha=-1"),
        (
            "preset=reinforce&steps=3&changes=2:reset;1:reset",
            "step order",
        ),
        (
            "preset=reinforce&steps=3&changes=9:reset",
            "after the last step",
        ),
        // Malformed percent-encoding; a key given twice.
        (
            "preset=reinforce&steps=3&alpha=%zz",
            "not valid percent-encoding",
        ),
        (
            "preset=reinforce&alpha=3&alpha=4&steps=3",
            "alpha was given twice",
        ),
        // The first part is named, the others counted.
        (
            "preset=reinforce&steps=3&bogus=1&world=%7B%22rows%22%3A0%7D&alpha=-2",
            "bogus=1: not a setting of a pglab run (and 2 more parts that cannot be applied)",
        ),
        (
            "preset=reinforce&steps=3&bogus=1&alpha=-2",
            "(and 1 more part that",
        ),
    ] {
        assert_link_refused(link, needle);
    }
    // The page's wording of what it goes on without is not the refusal's.
    let err = pglab(&["run", "--link", "preset=reinforce&alpha=3&alpha=4&steps=3"]).stderr;
    let err = String::from_utf8(err).unwrap();
    assert!(
        !err.contains("the last is used") && !err.contains("ignored"),
        "{err}"
    );
    // Thirty bad parts: one line, counting past the twenty notices the core keeps.
    let many: Vec<String> = (0..30).map(|i| format!("q{i}=1")).collect();
    let link = format!("preset=reinforce&steps=1&{}", many.join("&"));
    assert_link_refused(
        &link,
        "q0=1: not a setting of a pglab run (and 29 more parts",
    );
    // A link of no key of ours but a bad part names the part; one of nothing names the keys.
    assert_link_refused("utm=1", "utm=1: not a setting");
    assert_link_refused("", "names no run");
    // A side-by-side part that is not well formed, a panel that cannot be applied whole, a
    // panel without a preset (the page would show another in its place).
    for (link, panel, needle) in [
        (
            "compare=reinforce~nokey,true-gradient",
            "2",
            "compare: nokey: a panel's setting",
        ),
        (
            "compare=a,b,c,d,true-gradient",
            "1",
            "compare: the link names 5 panels",
        ),
        (
            "compare=reinforce~alpha:-2,true-gradient",
            "1",
            "panel 1: alpha=-2",
        ),
        ("compare=true-gradient,nope", "2", "panel 2: preset=nope"),
        (
            "compare=~steps:3,true-gradient",
            "1",
            "panel 1 of the side-by-side part names no preset",
        ),
    ] {
        assert_usage_error(&["run", "--link", link, "--panel", panel], needle);
    }
}

/// A good link applies whole: no line on stderr, and the run is the one its flags give; the
/// pages' own keys (compare, the embedded page's controls) are no setting and pass.
#[test]
fn a_good_link_runs_as_the_same_run_given_by_flags() {
    let flags = pglab(&[
        "run",
        "--preset",
        "reinforce",
        "--baseline",
        "off",
        "--alpha",
        "2.5",
        "--episodes",
        "8",
        "--seed",
        "99",
        "--steps",
        "21",
        "--trace",
    ]);
    let own = "preset=reinforce&baseline=off&alpha=2.5&k=8&seed=99&steps=0";
    for link in [
        own.to_string(),
        format!("https://example.org/?{own}#top"),
        format!("{own}&compare=reinforce~baseline:off,true-gradient"),
        format!("{own}&controls=full"),
    ] {
        let out = pglab(&["run", "--link", &link, "--steps", "21", "--trace"]);
        assert!(
            out.stderr.is_empty(),
            "{link}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(stdout_text(&out), stdout_text(&flags), "{link}");
    }
    // Steps in the link are replayed: 15 of them, then 6 more, are the same 21 lines.
    let replayed = pglab(&[
        "run",
        "--link",
        "preset=reinforce&baseline=off&alpha=2.5&k=8&seed=99&steps=15",
        "--steps",
        "6",
        "--trace",
    ]);
    assert_eq!(stdout_text(&replayed), stdout_text(&flags));
    let episode = pglab(&[
        "episode",
        "--link",
        &format!("{own}&compare=x,y&controls=minimal"),
    ]);
    assert!(episode.stderr.is_empty());
    assert_eq!(lines(&episode).len(), 1);
}

/// A refused number is quoted as it was written, in a flag, a link and a run description:
/// `1e-400` is not "got 0" (the 0 it parses to), `1e308` is not 309 digits.
#[test]
fn a_refused_number_is_quoted_as_written() {
    let scratch = Scratch::new("quoted");
    let huge_steps = scratch.file("steps.json", r#"{"steps": 1e308}"#);
    let huge_alpha = scratch.file("alpha.json", r#"{"start": {"alpha": 1e308}}"#);
    for (args, shown) in [
        (vec!["run", "--alpha", "1e-400"], "got '1e-400'"),
        (vec!["run", "--alpha", "1e308"], "got '1e308'"),
        (vec!["run", "--tau", "1e308"], "got '1e308'"),
        (
            vec!["run", "--link", "alpha=1e-400&steps=1"],
            "got '1e-400'",
        ),
        (vec!["run", "--link", "alpha=1e308&steps=1"], "got '1e308'"),
        (vec!["run", "--recipe", &huge_steps], "got 1e308"),
        (vec!["run", "--recipe", &huge_alpha], "got 1e308"),
    ] {
        assert_usage_error(&args, shown);
        let err = String::from_utf8(pglab(&args).stderr).unwrap();
        assert!(
            !err.contains("got 0") && !err.contains(&"0".repeat(20)),
            "{err}"
        );
    }
}

// ---- estimate ----

#[test]
fn estimate_reads_back_what_it_prints_and_theorem_2_holds_with_features() {
    let scratch = Scratch::new("estimate");
    let first = pglab(&[
        "estimate",
        "--critic",
        "compatible",
        "--features",
        "rowcol",
        "--samples",
        "2",
        "--theta-seed",
        "3",
    ]);
    let rows = lines(&first);
    assert_eq!(rows.len(), 3);
    let theta = vector(&rows[0]["theta"], 40);
    let mean = theta.iter().sum::<f64>() / 40.0;
    let var = theta.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 39.0;
    assert!(
        mean.abs() < 0.5 && (0.5..1.6).contains(&var),
        "N(0, 1)? mean {mean}, var {var}"
    );
    assert_eq!(
        rows[1], rows[2],
        "a deterministic critic gives the same estimate twice"
    );
    // The {"theta": ...} line is a theta file, and gives the same estimates.
    let text = stdout_text(&first);
    let theta_file = scratch.file("theta.json", text.lines().next().unwrap());
    let again = pglab(&[
        "estimate",
        "--critic",
        "compatible",
        "--features",
        "rowcol",
        "--samples",
        "2",
        "--theta",
        &theta_file,
    ]);
    assert_eq!(
        stdout_text(&again),
        text.lines()
            .skip(1)
            .map(|l| format!("{l}\n"))
            .collect::<String>()
    );
    // Theorem 2 with 40 features: the compatible estimate is g*; the other critics are not.
    let at = |critic: &str| {
        vector(
            &lines(&pglab(&[
                "estimate",
                "--critic",
                critic,
                "--features",
                "rowcol",
                "--samples",
                "1",
                "--theta",
                &theta_file,
            ]))[0],
            40,
        )
    };
    let truth = at("true");
    let scale = truth.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(scale > 1e-6);
    let gap = |g: &[f64]| {
        g.iter()
            .zip(&truth)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()))
    };
    assert!(gap(&at("compatible")) <= 1e-9 * scale);
    for critic in ["incompatible", "unweighted", "natural"] {
        assert!(gap(&at(critic)) > 1e-6 * scale, "{critic} equals g*");
    }

    // A line of `run --trace` is a theta file too; the true estimate there is its grad.
    let run = pglab(&["run", "--features", "coords", "--steps", "4", "--trace"]);
    let last = stdout_text(&run).lines().last().unwrap().to_string();
    let line_file = scratch.file("line.json", &last);
    let est = pglab(&[
        "estimate",
        "--critic",
        "true",
        "--features",
        "coords",
        "--samples",
        "1",
        "--theta",
        &line_file,
    ]);
    let grad = pglab_core::text::read_json::<Value>(&last, "line").unwrap();
    assert_eq!(
        bits(&flat(&exact_lines(&est)[0])),
        bits(&flat(grad.get("grad").unwrap()))
    );

    // The corridor, aliased: K = 4.
    let rows = lines(&pglab(&[
        "estimate",
        "--critic",
        "sampled",
        "--world",
        "corridor",
        "--features",
        "aliased",
        "--samples",
        "3",
        "--theta-seed",
        "1",
        "--horizon",
        "50",
    ]));
    assert_eq!(rows.len(), 4);
    for r in &rows[1..] {
        vector(r, 4);
    }
}

// ---- bad input ----

#[test]
fn estimate_summary_is_the_mean_alignment_and_total_variance_of_the_lines_above_it() {
    let args = |extra: &[&'static str]| {
        let mut a = vec![
            "estimate",
            "--critic",
            "sampled",
            "--baseline",
            "off",
            "--episodes",
            "1",
            "--samples",
            "100",
            "--theta-seed",
            "4",
        ];
        a.extend_from_slice(extra);
        a
    };
    let with = pglab(&args(&["--summary"]));
    let plain = pglab(&args(&[]));
    let rows = lines(&with);
    assert_eq!(rows.len(), 102, "theta, 100 estimates, the summary");
    // The same lines as without --summary, then one more.
    assert!(stdout_text(&with).starts_with(&stdout_text(&plain)));
    let truth = grid(
        &lines(&pglab(&[
            "estimate",
            "--critic",
            "true",
            "--samples",
            "1",
            "--theta-seed",
            "4",
        ]))[1],
        25,
    );
    let ests: Vec<Vec<f64>> = rows[1..101].iter().map(|r| grid(r, 25)).collect();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let cosines: Vec<f64> = ests
        .iter()
        .filter(|g| dot(g, g) > 0.0)
        .map(|g| dot(g, &truth) / (dot(g, g).sqrt() * dot(&truth, &truth).sqrt()))
        .collect();
    let m = ests.len() as f64;
    let mean: Vec<f64> = (0..100)
        .map(|j| ests.iter().map(|g| g[j]).sum::<f64>() / m)
        .collect();
    let variance = ests.iter().map(|g| dot(g, g)).sum::<f64>() / m - dot(&mean, &mean);
    let s = &rows[101]["summary"];
    assert_eq!(f(&s["samples"]), 100.0);
    assert_eq!(f(&s["undefined_alignments"]), 100.0 - cosines.len() as f64);
    let want = cosines.iter().sum::<f64>() / cosines.len() as f64;
    assert!((f(&s["mean_alignment"]) - want).abs() < 1e-12, "{s}");
    assert!(
        (f(&s["total_variance"]) - variance).abs() < 1e-12 * (1.0 + variance),
        "{s}"
    );
}

#[test]
fn bad_input_is_one_short_line_exit_2_and_no_stdout() {
    let scratch = Scratch::new("bad");
    let world = |name: &str, text: &str| scratch.file(name, text);
    let goal = r#""terminals": [{"at": [0, 2], "reward": 1, "name": "goal"}]"#;
    let overlap = world(
        "overlap.json",
        &format!(
            r#"{{"rows": 3, "cols": 3, "start": [2, 0], "gamma": 0.9, {goal}, "walls": [[0, 2]]}}"#
        ),
    );
    let no_terminal = world(
        "none.json",
        r#"{"rows": 3, "cols": 3, "start": [2, 0], "gamma": 0.9, "terminals": []}"#,
    );
    let start_on_wall = world(
        "start.json",
        &format!(
            r#"{{"rows": 3, "cols": 3, "start": [2, 0], "gamma": 0.9, {goal}, "walls": [[2, 0]]}}"#
        ),
    );
    let sized = |rows: u32| {
        world(
            &format!("rows{rows}.json"),
            &format!(r#"{{"rows": {rows}, "cols": 3, "start": [0, 0], "gamma": 0.9, {goal}}}"#),
        )
    };
    let (rows0, rows101) = (sized(0), sized(101));
    let gamma = |g: &str| {
        world(
            &format!("gamma{g}.json"),
            &format!(r#"{{"rows": 3, "cols": 3, "start": [2, 0], "gamma": {g}, {goal}}}"#),
        )
    };
    let (gamma0, gamma15) = (gamma("0"), gamma("1.5"));
    // With gamma = 1 the walled-in corner (2, 0) cannot reach the goal.
    let stranded = world(
        "stranded.json",
        &format!(
            r#"{{"rows": 3, "cols": 3, "start": [0, 0], "gamma": 1, {goal}, "walls": [[1, 0], [2, 1]]}}"#
        ),
    );
    let unknown_key = world(
        "key.json",
        &format!(r#"{{"rows": 3, "cols": 3, "start": [2, 0], "gamma": 0.9, {goal}, "wals": []}}"#),
    );
    let not_json = world("text.json", "rows = 3");
    let huge = world("huge.json", &" ".repeat(5 << 20));
    let bad_recipe = world("recipe.json", r#"{"steps": 3, "frobs": 1}"#);
    let wide = serde_json::to_string(&vec![[0.0; 4]; 25]).unwrap();
    let tabular_theta = world("tabular.json", &wide);
    let flat100 = world(
        "flat100.json",
        &serde_json::to_string(&vec![0.0; 100]).unwrap(),
    );
    let flat40 = world(
        "flat40.json",
        &serde_json::to_string(&vec![0.0; 40]).unwrap(),
    );
    let short_rows = world(
        "short.json",
        &serde_json::to_string(&vec![[0.0; 3]; 25]).unwrap(),
    );
    let dir = scratch.path().to_str().unwrap().to_string();
    let fifo = scratch.path().join("fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let fifo = fifo.to_str().unwrap().to_string();
    let long = "x".repeat(100 * 1024);
    let long_flag = format!("--{long}");

    let est = ["estimate", "--critic", "true", "--samples", "1"];
    let with = |head: &[&str], tail: &[&str]| -> Vec<String> {
        head.iter().chain(tail).map(|s| s.to_string()).collect()
    };
    // (arguments, what the message must mention)
    let cases: Vec<(Vec<String>, &str)> = vec![
        // World files.
        (with(&["world", "--world"], &[&overlap]), "same cell"),
        (with(&["world", "--world"], &[&no_terminal]), "terminals"),
        (with(&["world", "--world"], &[&start_on_wall]), "start"),
        (with(&["world", "--world"], &[&rows0]), "rows"),
        (with(&["world", "--world"], &[&rows101]), "rows"),
        (with(&["world", "--world"], &[&gamma0]), "gamma"),
        (with(&["world", "--world"], &[&gamma15]), "gamma"),
        (with(&["world", "--world"], &[&stranded]), "(2, 0)"),
        (with(&["world", "--world"], &[&unknown_key]), "wals"),
        (with(&["world", "--world"], &[&not_json]), "--world"),
        (with(&["world", "--world"], &[&huge]), "4 MB"),
        (
            with(&["world", "--world"], &["/dev/zero"]),
            "not a regular file",
        ),
        (with(&["world", "--world"], &[&dir]), "a directory"),
        (
            with(&["world", "--world"], &["/no/such/world.json"]),
            "--world",
        ),
        (with(&["run", "--world"], &[&overlap]), "--world"),
        (
            with(&est, &["--theta-seed", "1", "--world", &gamma15]),
            "--world",
        ),
        // Run flags: every value is checked by the knob table and named by its flag.
        (with(&["run", "--features"], &["bogus"]), "--features"),
        (
            with(&["run", "--features"], &["bogus"]),
            "tabular, rowcol, coords, aliased",
        ),
        (
            with(&["run", "--critic-features"], &["bogus"]),
            "--critic-features",
        ),
        (with(&["run", "--critic"], &["greedy"]), "--critic"),
        (with(&["run", "--baseline"], &["maybe"]), "on or off"),
        (
            with(&["run", "--schedule"], &["sometimes"]),
            "constant, shrinking",
        ),
        (with(&["run", "--tau"], &["0"]), "--tau"),
        (with(&["run", "--episodes"], &["0"]), "--episodes"),
        (with(&["run", "--episodes"], &["10001"]), "--episodes"),
        (with(&["run", "--horizon"], &["0"]), "--horizon"),
        (with(&["run", "--seed"], &["-1"]), "--seed"),
        (with(&["run", "--seed"], &["1.5"]), "--seed"),
        (with(&["run", "--steps"], &["x"]), "--steps"),
        (with(&["run", "--steps"], &["-1"]), "--steps"),
        (
            with(&["run", "--alpha"], &["-1e-5"]),
            "alpha must be a number from 0.1 to 1000",
        ),
        (with(&["run", "--alpha"], &["nan"]), "--alpha"),
        (with(&["run", "--alpha"], &["inf"]), "--alpha"),
        (with(&["run", "--alpha"], &["2e3"]), "from 0.1 to 1000"),
        (with(&["run", "--alpha"], &["0.09"]), "from 0.1 to 1000"),
        (with(&["run", "--preset"], &["nope"]), "--preset"),
        (with(&["run"], &["--bogus"]), "--bogus"),
        // Replays: nothing but --steps and --trace may come with them.
        (
            with(&["run", "--recipe", &bad_recipe], &["--alpha", "3"]),
            "cannot be used",
        ),
        (
            with(
                &["run", "--recipe", &bad_recipe],
                &["--preset", "reinforce"],
            ),
            "cannot be used",
        ),
        (
            with(&["run", "--link", "steps=1"], &["--world", "corridor"]),
            "cannot be used",
        ),
        // The learner's epsilon and the learner itself too: a replay's settings are its own.
        (
            with(&["run", "--recipe", &bad_recipe], &["--epsilon", "0.5"]),
            "cannot be used",
        ),
        (
            with(&["run", "--link", "steps=1"], &["--learner", "sarsa"]),
            "cannot be used",
        ),
        (
            with(&["run", "--link", "steps=1"], &["--recipe", &bad_recipe]),
            "cannot be used",
        ),
        (with(&["run", "--recipe"], &[&bad_recipe]), "frobs"),
        (with(&["run", "--recipe"], &[&not_json]), "--recipe"),
        (
            with(&["run", "--recipe"], &["/dev/zero"]),
            "not a regular file",
        ),
        (with(&["run", "--recipe"], &[&dir]), "a directory"),
        (with(&["run", "--link"], &["foo=1&bar=2"]), "--link"),
        // Estimates.
        (with(&est, &[]), "--theta"),
        (
            with(&est, &["--theta-seed", "1", "--theta", "f"]),
            "--theta",
        ),
        (with(&est, &["--theta", "/no/such/file"]), "--theta"),
        (
            with(&est, &["--theta", "/dev/zero"]),
            "a device, not a regular file",
        ),
        (
            with(&est, &["--theta", &dir]),
            "a directory, not a regular file",
        ),
        (with(&est, &["--theta", &fifo]), "FIFO"),
        (with(&est, &["--theta", &not_json]), "--theta"),
        (
            with(&est, &["--theta", &flat100]),
            "an array of 25 arrays of 4 numbers",
        ),
        (with(&est, &["--theta", &short_rows]), "entry 0"),
        (
            with(&est, &["--features", "rowcol", "--theta", &tabular_theta]),
            "flat array of 40 numbers",
        ),
        (
            with(&est, &["--features", "rowcol", "--theta", &flat100]),
            "got an array of 100 numbers",
        ),
        (
            with(&est, &["--features", "coords", "--theta", &flat40]),
            "flat array of 12",
        ),
        (
            with(
                &["estimate", "--critic", "true", "--samples", "0"],
                &["--theta-seed", "1"],
            ),
            "--samples",
        ),
        (
            with(
                &["estimate", "--critic", "bogus", "--samples", "1"],
                &["--theta-seed", "1"],
            ),
            "--critic",
        ),
        // 100 KB values: the message quotes a clip of them.
        (with(&["run", "--alpha"], &[&long]), "--alpha"),
        (with(&["run", "--critic"], &[&long]), "--critic"),
        (with(&["run", "--steps"], &[&long]), "--steps"),
        (with(&["run", "--preset"], &[&long]), "--preset"),
        (with(&["run", "--world"], &[&long]), "--world"),
        (with(&["run", "--recipe"], &[&long]), "--recipe"),
        (with(&["run", "--link"], &[&long]), "--link"),
        (with(&["run"], &[&long_flag]), "unexpected argument"),
        (with(&est, &["--theta", &long]), "--theta"),
        (vec![long.clone()], "unrecognized subcommand"),
        (vec!["frobnicate".into()], "frobnicate"),
    ];
    for (args, needle) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_usage_error(&args, needle);
    }
}

#[test]
fn a_refused_step_keeps_the_lines_before_it_and_exits_1() {
    // Three small steps on the corridor, then a huge one: the policy it would make almost
    // never finishes (gamma = 1), so the solve is singular and the step is refused.
    let out = pglab(&[
        "run",
        "--link",
        "world=corridor&features=aliased&alpha=0.1&steps=3&changes=3:alpha=1000",
        "--steps",
        "5",
    ]);
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("pglab: step 3 was refused"), "{err}");
    let printed: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(printed.len(), 3);
    assert!((f(&printed[0]["return"]) + 24.0).abs() < 1e-9);
}

#[test]
fn a_closed_pipe_ends_quietly_with_status_0() {
    let mut child = Command::new(BIN)
        .args(["run", "--steps", "100000", "--trace"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("{\"step\":0,"), "{first}");
    // The reader is dropped here: the pipe closes with 100,000 lines still to write.
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn help_explains_each_command_and_flag_with_examples() {
    let out = pglab(&["--help"]);
    let text = stdout_text(&out);
    for cmd in ["world", "run", "estimate"] {
        assert!(
            text.contains(&format!("pglab {cmd} ")),
            "no example for {cmd}"
        );
    }
    // (command, flags its help must list)
    let cases: &[(&str, &[&str])] = &[
        ("world", &["--world"]),
        (
            "run",
            &[
                "--preset",
                "--steps",
                "--seed",
                "--alpha",
                "--critic",
                "--baseline",
                "--episodes",
                "--horizon",
                "--world",
                "--features",
                "--critic-features",
                "--schedule",
                "--tau",
                "--trace",
                "--recipe",
                "--link",
                "unweighted",
                "natural",
                "shrinking",
                "aliased",
            ],
        ),
        (
            "estimate",
            &[
                "--critic",
                "--baseline",
                "--episodes",
                "--horizon",
                "--world",
                "--features",
                "--critic-features",
                "--samples",
                "--seed",
                "--theta",
                "--theta-seed",
            ],
        ),
    ];
    for (cmd, flags) in cases {
        let text = stdout_text(&pglab(&[cmd, "--help"]));
        assert!(text.contains("Examples:"), "{cmd}");
        assert!(text.contains(&format!("pglab {cmd}")), "{cmd}");
        for flag in *flags {
            assert!(text.contains(flag), "{cmd} --help lacks {flag}");
        }
    }
    // A bare `pglab` is a usage error in one line, naming the commands.
    let bare = pglab(&[]);
    assert_eq!(bare.status.code(), Some(2));
    assert!(bare.stdout.is_empty());
    let err = String::from_utf8(bare.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    for cmd in ["run", "world", "estimate", "episode"] {
        assert!(err.contains(cmd), "{err}");
    }
}

#[test]
fn episode_prints_the_paths_the_page_draws_from_the_runs_policy() {
    // The run a link describes, replayed in process: the paths are the core's from its policy.
    let link = "preset=reinforce&steps=12";
    let read = pglab_core::Recipe::from_query(link, &[], 1000);
    let sim = Simulation::from_recipe(&read.recipe.unwrap()).unwrap();
    let world = sim.world();
    let out = lines(&pglab(&["episode", "--link", link, "--count", "20"]));
    assert_eq!(out.len(), 20);
    let start = world.start();
    for (k, path) in out.iter().enumerate() {
        let seed = pglab_core::instruments::trajectory::episode_seed(sim.settings().seed, k as u64);
        assert_eq!(path["seed"].as_u64().unwrap(), seed);
        let cells: Vec<(usize, usize)> = path["cells"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                (
                    c[0].as_u64().unwrap() as usize,
                    c[1].as_u64().unwrap() as usize,
                )
            })
            .collect();
        assert_eq!(cells[0], (start.row, start.col));
        let actions = path["actions"].as_array().unwrap();
        let rewards = path["rewards"].as_array().unwrap();
        assert_eq!(cells.len(), actions.len() + 1);
        assert_eq!(path["moves"].as_u64().unwrap() as usize, actions.len());
        // Each move is the world's, and the return the discounted sum of the rewards.
        let mut g = 0.0;
        for (t, a) in actions.iter().enumerate() {
            let s = world.index(Cell::new(cells[t].0, cells[t].1)).unwrap();
            let a = a.as_u64().unwrap() as usize;
            let next = world.cell(world.next(s, a));
            assert_eq!((next.row, next.col), cells[t + 1]);
            assert_eq!(f(&rewards[t]), world.reward(s, a));
            g += world.gamma().powi(t as i32) * f(&rewards[t]);
        }
        assert!((g - f(&path["return"])).abs() < 1e-12);
        let last = cells[cells.len() - 1];
        match path["end"].as_str().unwrap() {
            "terminal" => {
                let t = &path["terminal"];
                assert_eq!(
                    (
                        t["row"].as_u64().unwrap() as usize,
                        t["col"].as_u64().unwrap() as usize
                    ),
                    last
                );
            }
            "cut" => assert_eq!(actions.len(), sim.settings().horizon),
            other => panic!("end {other}"),
        }
    }
    // --from k starts at path k: the same lines, bit for bit.
    let later = stdout_text(&pglab(&[
        "episode", "--link", link, "--from", "7", "--count", "2",
    ]));
    let all = stdout_text(&pglab(&["episode", "--link", link, "--count", "9"]));
    assert_eq!(
        later.lines().collect::<Vec<_>>(),
        all.lines().skip(7).collect::<Vec<_>>()
    );
    assert_usage_error(&["episode", "--link", link, "--count", "0"], "--count");
    assert_usage_error(&["episode", "--link", link, "--count", "100001"], "--count");
    assert_usage_error(&["episode", "--link", "colour=red"], "--link");
}

#[test]
fn world_prints_the_class_best_of_features() {
    // The aliased corridor: the closed form -(6 + 4 sqrt 2) = -11.657, at right share 2 - sqrt 2.
    let v = &lines(&pglab(&[
        "world",
        "--world",
        "corridor",
        "--features",
        "aliased",
    ]))[0];
    let best = f(&v["class_best"]);
    assert!((best - -11.66).abs() < 0.01, "{v}");
    assert!((best - -(6.0 + 4.0 * 2f64.sqrt())).abs() < 1e-12, "{v}");
    assert!(v["class_best_method"]
        .as_str()
        .unwrap()
        .contains("closed form"));
    assert_eq!(f(&v["optimal_return"]), -3.0);
    // A table reaches J* (value iteration); coordinates on the classic world reach it by ascent.
    for (features, method) in [("tabular", "J*"), ("coords", "ascent")] {
        let v = &lines(&pglab(&["world", "--features", features]))[0];
        assert!(
            (f(&v["class_best"]) - CLASSIC_OPTIMUM).abs() < 1e-6,
            "{features}: {v}"
        );
        assert!(
            v["class_best_method"].as_str().unwrap().contains(method),
            "{v}"
        );
    }
    // SARSA's epsilon-greedy class on the corridor, by hand: greedy right moves right
    // 1 - 3 eps / 4, left eps / 4, stays eps / 2; J = J(p) / (1 - stay) with p the right share
    // of the moves and J(p) = (2p - 4) / (p (1 - p)).
    let eps = 0.2;
    let v = &lines(&pglab(&[
        "world",
        "--world",
        "corridor",
        "--features",
        "aliased",
        "--critic",
        "sarsa",
        "--epsilon",
        "0.2",
    ]))[0];
    let p = (1.0 - 0.75 * eps) / (1.0 - 0.5 * eps);
    let by_hand = (2.0 * p - 4.0) / (p * (1.0 - p)) / (1.0 - 0.5 * eps);
    assert!(
        (f(&v["class_best"]) - by_hand).abs() < 1e-9,
        "{v} vs {by_hand}"
    );
    assert!(v["class_best_method"]
        .as_str()
        .unwrap()
        .contains("epsilon-greedy"));
    // Without --features the line is as it was: no class best.
    let v = &lines(&pglab(&["world", "--world", "corridor"]))[0];
    assert!(v.get("class_best").is_none());
    // A bad epsilon or critic is refused before anything is printed.
    assert_usage_error(
        &["world", "--features", "aliased", "--epsilon", "2"],
        "--epsilon",
    );
    assert_usage_error(
        &["world", "--features", "aliased", "--critic", "nope"],
        "--critic",
    );
}

#[test]
fn panel_n_of_a_side_by_side_link_replays_as_its_own_link() {
    // The page's link after two panels were stepped to 15, panel 2's critic switched at 10
    // (tests/compare.test.mjs makes the same one in the browser).
    let link = "?preset=true-gradient&compare=reinforce~baseline:off~steps:15,compatible-critic~steps:15~changes:10:critic=incompatible";
    // Each panel's run, written out by hand as a link of its own.
    let own = [
        "preset=reinforce&baseline=off&steps=15",
        "preset=compatible-critic&steps=15&changes=10:critic=incompatible",
    ];
    for (i, own) in own.iter().enumerate() {
        let n = (i + 1).to_string();
        let panel = pglab(&[
            "run", "--link", link, "--panel", &n, "--steps", "3", "--trace",
        ]);
        assert!(
            panel.status.success(),
            "{}",
            String::from_utf8_lossy(&panel.stderr)
        );
        assert!(
            panel.stderr.is_empty(),
            "panel {n}: nothing refused, nothing said"
        );
        let direct = pglab(&["run", "--link", own, "--steps", "3", "--trace"]);
        assert_eq!(stdout_text(&panel), stdout_text(&direct), "panel {n}");
        assert_eq!(lines(&panel).len(), 15 + 3);
    }
    // Without --panel the link is the page's own simulation (the true gradient at step 0).
    let page = lines(&pglab(&["run", "--link", link, "--steps", "1"]));
    assert_eq!(page.len(), 1);
    assert_eq!(page[0]["critic"], "true");
    for (args, needle) in [
        (vec!["run", "--link", link, "--panel", "3"], "from 1 to 2"),
        (vec!["run", "--link", link, "--panel", "0"], "--panel"),
        (
            vec!["run", "--link", "preset=reinforce", "--panel", "1"],
            "no side-by-side part",
        ),
        (vec!["run", "--panel", "1"], "--link"),
    ] {
        assert_usage_error(&args, needle);
    }
}

/// `pglab world --world W > w.json && pglab run --world w.json` for every built-in world (with
/// `--features`, so the class best is printed too): the file is read back as the same world,
/// and its run starts at the built-in world's exact return.
#[test]
fn what_pglab_world_prints_is_a_world_file() {
    let dir = std::env::temp_dir().join(format!("pglab-world-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for &(name, _) in pglab_core::settings::gallery::BUILTIN_WORLDS.iter() {
        if name == "field" {
            // 100 x 100: the class best's ascent takes seconds; the plain line is enough.
            continue;
        }
        let out = pglab(&["world", "--world", name, "--features", "rowcol"]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let printed: Value = serde_json::from_str(text.trim()).unwrap();
        assert!(printed.get("optimal_return").is_some() && printed.get("class_best").is_some());
        let file = dir.join(format!("{name}.json"));
        std::fs::write(&file, &text).unwrap();
        let read = WorldSpec::from_json(&text).unwrap();
        assert_eq!(
            read,
            WorldSpec::builtin(name).unwrap(),
            "{name}: the same world"
        );
        let path = file.to_str().unwrap();
        let from_file = pglab(&[
            "run",
            "--world",
            path,
            "--features",
            "rowcol",
            "--steps",
            "3",
        ]);
        assert!(
            from_file.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&from_file.stderr)
        );
        let built_in = pglab(&[
            "run",
            "--world",
            name,
            "--features",
            "rowcol",
            "--steps",
            "3",
        ]);
        // The built-in world brings its recommended run and the file the default settings,
        // so the steps differ; at theta = 0 (line 0) both are the uniform policy on the same
        // world: the same exact return, bit for bit.
        let first = |o: &Output| -> f64 {
            let text = String::from_utf8_lossy(&o.stdout).to_string();
            let line: Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
            line["return"].as_f64().unwrap()
        };
        assert_eq!(
            first(&from_file).to_bits(),
            first(&built_in).to_bits(),
            "{name}"
        );
    }
    // A derived key of the wrong type is refused, named.
    let bad = r#"{"rows":1,"cols":2,"start":[0,0],"gamma":0.9,"terminals":[{"at":[0,1],"reward":1,"name":"g"}],"optimal_return":"high"}"#;
    let e = WorldSpec::from_json(bad).unwrap_err().to_string();
    assert!(e.contains("optimal_return") && e.contains("number"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `fixtures/`: the corpus of links, run descriptions and world files (docs/testing.md).
fn fixture(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(path)
}

/// The 64-bit FNV-1a hash of theta's little-endian bytes, in hex (scripts/fixtures.sh's).
fn theta_hash(theta: &[f64]) -> String {
    let h = theta
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        });
    format!("{h:016x}")
}

/// What the binary prints for the replay `args` name, against the outcome
/// scripts/fixtures.sh recorded: `describe`'s line, and the extra line of `run ... --steps 1
/// --trace` (theta's length and hash, and J's text as printed). One phrase per difference.
fn printed_differences(args: &[&str], want: &Value) -> Vec<String> {
    let run = |cmd: &[&str]| {
        let out = pglab(&[cmd, args].concat());
        match out.status.success() {
            true => Ok(String::from_utf8(out.stdout).unwrap()),
            false => Err(format!(
                "pglab {} exits {:?}: {}",
                cmd.join(" "),
                out.status.code(),
                String::from_utf8_lossy(&out.stderr).trim()
            )),
        }
    };
    let mut out = Vec::new();
    match run(&["describe"]) {
        Ok(text) if text.trim_end() == want["recipe"] => {}
        Ok(text) => out.push(format!("describe prints {}", text.trim_end())),
        Err(e) => out.push(e),
    }
    let text = match run(&["run", "--steps", "1", "--trace"]) {
        Ok(text) => text,
        Err(e) => return [out, vec![e]].concat(),
    };
    let last = text.lines().last().unwrap_or_default();
    let line: Value = serde_json::from_str(last).unwrap();
    let theta: Vec<f64> = match &line["theta"] {
        Value::Array(items) if items.iter().all(Value::is_array) => items
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(f))
            .collect(),
        v => v.as_array().unwrap().iter().map(f).collect(),
    };
    let (len, hash) = (theta.len(), theta_hash(&theta));
    if Some(len as u64) != want["theta"]["len"].as_u64() || hash != want["theta"]["fnv1a64"] {
        out.push(format!(
            "theta is {len} numbers hashing to {hash}, recorded {}",
            want["theta"]
        ));
    }
    // J as printed: the text between "return": and the next comma.
    let ret = last
        .split_once(",\"return\":")
        .and_then(|(_, rest)| rest.split(',').next());
    if ret != want["return"].as_str() {
        out.push(format!(
            "J is printed {}, recorded {}",
            ret.unwrap_or("(no return)"),
            want["return"]
        ));
    }
    out
}

#[test]
fn the_fixture_corpus_prints_what_expected_json_recorded() {
    let expected: Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("expected.json")).unwrap()).unwrap();
    let mut failures = Vec::new();
    let mut check = |name: String, what: Vec<String>| {
        if !what.is_empty() {
            failures.push(format!("{name}:\n    {}", what.join("\n    ")));
        }
    };
    let links = expected["links"].as_array().unwrap();
    for want in links {
        let link = want["link"].as_str().unwrap();
        let name = format!("link {}", clipped(link));
        check(name.clone(), printed_differences(&["--link", link], want));
        for (i, panel) in want["panels"].as_array().into_iter().flatten().enumerate() {
            let n = (i + 1).to_string();
            check(
                format!("{name}, panel {n}"),
                printed_differences(&["--link", link, "--panel", &n], panel),
            );
        }
    }
    let recipes = expected["recipes"].as_object().unwrap();
    for (file, want) in recipes {
        let path = fixture(&format!("recipes/{file}"));
        let what = printed_differences(&["--recipe", path.to_str().unwrap()], want);
        check(format!("fixtures/recipes/{file}"), what);
    }
    let worlds = expected["worlds"].as_object().unwrap();
    for (file, want) in worlds {
        let path = fixture(&format!("worlds/{file}"));
        let out = pglab(&["world", "--world", path.to_str().unwrap()]);
        let line = String::from_utf8_lossy(&out.stdout).trim_end().to_string();
        let world = want["world"].as_str().unwrap();
        let recorded = format!(
            "{},\"optimal_return\":{}}}",
            world.strip_suffix('}').unwrap(),
            want["optimal_return"].as_str().unwrap()
        );
        if line != recorded {
            let err = String::from_utf8_lossy(&out.stderr);
            check(
                format!("fixtures/worlds/{file}"),
                vec![format!(
                    "pglab world prints {line}{err}\n      recorded {recorded}"
                )],
            );
        }
    }
    assert!(links.len() >= 10 && recipes.len() >= 10 && worlds.len() >= 10);
    assert!(
        failures.is_empty(),
        "{} fixtures print other than fixtures/expected.json recorded (scripts/fixtures.sh; rerun it only if the change is meant):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn describe_prints_the_run_description_a_link_or_a_file_reads_as() {
    let link = "preset=reinforce&steps=27&changes=12:baseline=off;18:seed=3141;20:reset";
    let printed = stdout_text(&pglab(&["describe", "--link", link]));
    assert_eq!(printed.lines().count(), 1);
    let read = pglab_core::Recipe::from_query(link, &[], 1_000_000);
    assert_eq!(printed.trim_end(), read.recipe.unwrap().to_json());
    // run --recipe reads it back as the run the link describes, line for line.
    let scratch = Scratch::new("describe");
    let file = scratch.file("run.json", &printed);
    let by_file = pglab(&["run", "--recipe", &file, "--steps", "1", "--trace"]);
    let by_link = pglab(&["run", "--link", link, "--steps", "1", "--trace"]);
    assert_eq!(stdout_text(&by_file), stdout_text(&by_link));
    // A file describes itself; a panel is its setup's run.
    assert_eq!(
        stdout_text(&pglab(&["describe", "--recipe", &file])),
        printed
    );
    let panel = pglab(&[
        "describe",
        "--link",
        "compare=reinforce~baseline:off,true-gradient",
        "--panel",
        "1",
    ]);
    assert!(stdout_text(&panel).contains(r#""preset":"reinforce""#));
    // Strict as run is: what it refuses, this refuses, in one line.
    assert_usage_error(
        &["describe", "--link", "preset=nope"],
        "unknown preset 'nope'",
    );
    assert_usage_error(
        &["describe", "--link", "steps=5&changes=9:reset"],
        "after the last step",
    );
    let bad = scratch.file("bad.json", r#"{"colour": "red"}"#);
    assert_usage_error(&["describe", "--recipe", &bad], "unknown key \"colour\"");
    assert_usage_error(&["describe"], "--recipe");
    assert_usage_error(&["describe", "--recipe", &file, "--link", link], "--link");
}
