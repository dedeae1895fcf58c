//! The link codec under a fuzz of hostile addresses (the browser suite mounts a few of the
//! same kind, tests/hardening.test.mjs): every query is read without a panic, every part it
//! should ignore is named in a notice, a query of good parts only gets none, and the run it
//! describes starts and steps (or has its step refused with the reason, where a good step size
//! is too large for the corridor). Each query is built from its parts by hand, with the words a
//! notice must then carry, not from the codec.

use pglab_core::{Recipe, Simulation};
use proptest::prelude::*;

const GOOD: [(&str, &[&str]); 10] = [
    (
        "preset",
        &[
            "true-gradient",
            "reinforce",
            "few-features",
            "stochastic-optimum",
            "natural-gradient",
        ],
    ),
    (
        "critic",
        &[
            "true",
            "compatible",
            "incompatible",
            "sampled",
            "natural",
            "unweighted",
        ],
    ),
    ("alpha", &["0.5", "2", "5", "20"]),
    ("k", &["1", "3", "8"]),
    ("h", &["10", "200"]),
    ("seed", &["0", "7", "123456789"]),
    ("baseline", &["on", "off"]),
    ("schedule", &["constant", "shrinking"]),
    ("tau", &["5", "100"]),
    ("cf", &["axes", "rowcol"]),
];

const BAD: [(&str, &[&str]); 12] = [
    ("preset", &["nope", "__proto__", "constructor", "toString"]),
    ("critic", &["oracle", "TRUE", "", "constructor"]),
    (
        "alpha",
        &["abc", "-1", "0", "NaN", "Infinity", "1e999", "0x10", ""],
    ),
    ("k", &["0", "1.5", "10001", "-3", "0x8"]),
    ("h", &["0", "10001", "1e2"]),
    ("seed", &["-4", "9007199254740993", "1.5", "0x10"]),
    ("baseline", &["maybe", "1", "yes"]),
    ("schedule", &["sometimes"]),
    ("tau", &["1e400", "-5"]),
    ("cf", &["0x10", "pixels"]),
    ("features", &["pixels", "__proto__"]),
    ("steps", &["-1", "1.5", "1e3", "0x10", "1000001"]),
];

const UNKNOWN: [&str; 10] = [
    "constructor",
    "__proto__",
    "toString",
    "hasOwnProperty",
    "valueOf",
    "prototype",
    "colour",
    "x",
    "PRESET",
    "Preset",
];
const MALFORMED: [&str; 4] = ["x=%E0%A4%A", "alpha=%zz", "%=1", "k=%"];
/// A change item, and whether a notice must name it.
const CHANGES: [(&str, bool); 8] = [
    ("critic=compatible", false),
    ("reset", false),
    ("alpha=5", false),
    ("constructor=1", true),
    ("__proto__=x", true),
    ("oops", true),
    ("k=abc", true),
    ("world=corridor", true),
];

/// A query from its parts, as (kind, which, value) draws, and the words its notices must
/// carry. At most `steps` steps are asked for (0 to 19 here: the replay is the codec's, not
/// the point).
fn query(
    steps: Option<u64>,
    parts: &[(usize, usize, usize)],
    changes: &[(usize, usize)],
) -> (String, Vec<String>) {
    let mut out: Vec<String> = Vec::new();
    let mut expect = Vec::new();
    let mut used: Vec<String> = Vec::new();
    let mut steps_kept = steps;
    if let Some(n) = steps {
        out.push(format!("steps={n}"));
        used.push("steps".into());
    }
    for &(kind, which, value) in parts {
        match kind % 4 {
            0 => {
                let (k, vs) = GOOD[which % GOOD.len()];
                if used.iter().any(|u| u == k) {
                    continue;
                }
                used.push(k.into());
                out.push(format!("{k}={}", vs[value % vs.len()]));
            }
            1 => {
                let (k, vs) = BAD[which % BAD.len()];
                if used.iter().any(|u| u == k) {
                    continue;
                }
                let v = vs[value % vs.len()];
                used.push(k.into());
                out.push(format!("{k}={v}"));
                if k == "steps" {
                    steps_kept = None;
                }
                expect.push(format!("ignored {k}={v}"));
            }
            2 => {
                let k = UNKNOWN[which % UNKNOWN.len()];
                if used.iter().any(|u| u == k) {
                    continue;
                }
                used.push(k.into());
                out.push(format!("{k}=v"));
                expect.push(format!("ignored {k}=v: not a setting of a pglab run"));
            }
            _ => {
                let p = MALFORMED[which % MALFORMED.len()];
                let k = p.split('=').next().unwrap_or("");
                if used.iter().any(|u| u == k || u == "malformed") {
                    continue;
                }
                used.push(k.into());
                used.push("malformed".into());
                out.push(p.into());
                expect.push("it is not valid percent-encoding".into());
            }
        }
    }
    // Changes only within a replay of known length.
    if let (Some(n), false) = (steps_kept, changes.is_empty()) {
        let mut at = 0u64;
        let mut items = Vec::new();
        for &(gap, which) in changes {
            at = (at + gap as u64 % 8).min(n);
            let (item, named) = CHANGES[which % CHANGES.len()];
            let item = if item == "oops" {
                "oops".to_string()
            } else {
                format!("{at}:{item}")
            };
            if named {
                expect.push(format!("ignored the change {item}"));
            }
            items.push(item);
        }
        out.push(format!("changes={}", items.join(";")));
    }
    (out.join("&"), expect)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn every_hostile_address_is_read_named_and_runs(
        steps in prop::option::of(0u64..20),
        parts in prop::collection::vec((0usize..4, 0usize..100, 0usize..100), 0..6),
        changes in prop::collection::vec((0usize..40, 0usize..100), 0..4),
    ) {
        let (q, expect) = query(steps, &parts, &changes);
        let read = Recipe::from_query(&q, &[], 1_000_000);
        let notices = read.notices.join("\n");
        for word in &expect {
            prop_assert!(notices.contains(word.as_str()), "{q}: no notice names \"{word}\": {notices}");
        }
        if expect.is_empty() {
            prop_assert!(read.notices.is_empty(), "{q}: a good link with notices: {notices}");
        }
        // The page runs the defaults when the query names nothing of ours.
        let recipe = read.recipe.unwrap_or_else(|| Recipe::fresh(None));
        // A step too large for the corridor (gamma = 1: a policy that almost never ends) is
        // refused with its reason, in the replay or in the step after it, and the run stays
        // as it was; the page says so (preset=stochastic-optimum&alpha=5, or its
        // critic=unweighted). Any other error is a fault.
        let refused = |e: &pglab_core::Error| matches!(e, pglab_core::Error::Singular);
        let mut sim = match Simulation::from_recipe(&recipe) {
            Ok(sim) => sim,
            Err(e) if refused(&e) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{q}: {e}"))),
        };
        let k = sim.step_count();
        match sim.step() {
            Ok(_) => prop_assert_eq!(sim.step_count(), k + 1),
            Err(e) if refused(&e) => prop_assert_eq!(sim.step_count(), k),
            Err(e) => return Err(TestCaseError::fail(format!("{q}: {e}"))),
        }
    }
}

#[test]
fn the_fuzz_builds_what_it_means() {
    let (q, expect) = query(
        Some(5),
        &[(1, 2, 0), (2, 6, 0), (0, 0, 1)],
        &[(3, 3), (1, 1)],
    );
    assert_eq!(
        q,
        "steps=5&alpha=abc&colour=v&preset=reinforce&changes=3:constructor=1;4:reset"
    );
    assert_eq!(
        expect,
        [
            "ignored alpha=abc",
            "ignored colour=v: not a setting of a pglab run",
            "ignored the change 3:constructor=1"
        ]
    );
}
