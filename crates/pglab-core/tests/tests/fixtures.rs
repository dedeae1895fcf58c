//! The committed corpus (`fixtures/`, docs/testing.md): every page link of
//! `fixtures/links.txt` (and every panel of a side-by-side one), run description of
//! `fixtures/recipes/` and world file of `fixtures/worlds/` still reads as the run (or world)
//! `fixtures/expected.json` recorded and replays to the same theta and J, every bit. The
//! expected outcomes come from the release CLI (`scripts/fixtures.sh`: `pglab describe`,
//! `pglab run ... --steps 1 --trace`, `pglab world`), a second build of the core that steps
//! the run in its own loop; here the core's reader and `Simulation::from_recipe` replay it.
//! Every fixture is checked and every one that differs is named, with what differs.

use std::collections::BTreeSet;
use std::path::PathBuf;

use pglab_core::simulation::compare;
use pglab_core::simulation::recipe::MAX_REPLAY_STEPS;
use pglab_core::{optimal_return, Recipe, Simulation, World, WorldSpec};
use serde_json::Value;

/// The keys the pages read themselves, which `pglab run --link` lets pass (the CLI's list).
const PAGE_KEYS: [&str; 2] = [compare::LINK_KEY, "controls"];

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn read(path: &str) -> String {
    let path = fixtures().join(path);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The 64-bit FNV-1a hash of some bytes.
fn fnv1a64_of(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The hash of the numbers' little-endian bytes, in hex, as scripts/fixtures.sh takes it.
fn fnv1a64(theta: &[f64]) -> String {
    format!(
        "{:016x}",
        fnv1a64_of(theta.iter().flat_map(|x| x.to_le_bytes()))
    )
}

#[test]
fn fnv1a64_is_the_recorders_hash() {
    // The published FNV-1a 64 test vectors, and the hashes of [1.0] (bytes 00 .. 00 f0 3f),
    // [0.0] and [-0.0] that tests/helpers/fixtures.mjs gives.
    assert_eq!(fnv1a64_of(*b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a64_of(*b"foobar"), 0x8594_4171_f739_67e8);
    assert_eq!(fnv1a64(&[]), "cbf29ce484222325");
    assert_eq!(fnv1a64(&[1.0]), "aab1693229ba1db8");
    assert_eq!(fnv1a64(&[0.0]), "a8c7f832281a39c5");
    assert_eq!(fnv1a64(&[-0.0]), "a8c7783228196045", "every bit counts");
}

/// A string member of an expected entry.
fn text<'a>(v: &'a Value, key: &str) -> &'a str {
    v.get(key)
        .and_then(Value::as_str)
        .unwrap_or_else(|| panic!("expected.json: no string \"{key}\" in {v}"))
}

/// The shortest round-trip text of a number, as recorded, read back to its exact bits.
fn number(recorded: &str) -> f64 {
    recorded
        .parse()
        .unwrap_or_else(|e| panic!("expected.json: {recorded:?} is not a number: {e}"))
}

/// What differs between a replay of `recipe` and the recorded outcome `want` (`recipe`,
/// `theta.len`, `theta.fnv1a64`, `return`), one phrase each.
fn differences(recipe: &Recipe, want: &Value) -> Vec<String> {
    let mut out = Vec::new();
    let json = recipe.to_json();
    if json != text(want, "recipe") {
        out.push(format!(
            "reads as {json}\n      recorded {}",
            text(want, "recipe")
        ));
    }
    let sim = match Simulation::from_recipe(recipe) {
        Ok(sim) => sim,
        Err(e) => {
            out.push(format!("its replay was refused: {e}"));
            return out;
        }
    };
    let theta = &want["theta"];
    let (len, hash) = (sim.theta().len(), fnv1a64(sim.theta()));
    if Some(len as u64) != theta["len"].as_u64() || hash != text(theta, "fnv1a64") {
        out.push(format!(
            "theta is {len} numbers hashing to {hash}, recorded {theta}"
        ));
    }
    let ret = text(want, "return");
    if sim.ret().to_bits() != number(ret).to_bits() {
        out.push(format!("J is {:?}, recorded {ret}", sim.ret()));
    }
    out
}

/// A link read as `pglab run --link` reads it: whole, or the notices of what it left out.
fn strict(query: &str) -> Result<Recipe, String> {
    let read = Recipe::from_query(query, &PAGE_KEYS, MAX_REPLAY_STEPS);
    match read.recipe {
        Some(r) if read.ignored == 0 => Ok(r),
        Some(_) => Err(format!(
            "it no longer applies whole: {}",
            read.notices.join("; ")
        )),
        None => Err("it names no run".into()),
    }
}

/// `(line, link)` of links.txt (blank lines and `#` comments skipped, as the recorder does).
fn links() -> Vec<(usize, String)> {
    read("links.txt")
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim().to_string()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
        .collect()
}

fn json_files(dir: &str) -> BTreeSet<String> {
    std::fs::read_dir(fixtures().join(dir))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|f| f.ends_with(".json"))
        .collect()
}

/// `{name: entry}` of expected.json's `kind` (an object).
fn entries<'a>(expected: &'a Value, kind: &str) -> Vec<(&'a String, &'a Value)> {
    expected[kind]
        .as_object()
        .unwrap_or_else(|| panic!("expected.json: no object \"{kind}\""))
        .iter()
        .collect()
}

fn clip(s: &str) -> String {
    if s.chars().count() <= 100 {
        s.to_string()
    } else {
        format!("{}...", s.chars().take(100).collect::<String>())
    }
}

#[test]
fn every_fixture_reads_and_replays_as_recorded() {
    let expected: Value = serde_json::from_str(&read("expected.json")).unwrap();
    let mut failures: Vec<String> = Vec::new();
    let mut fail = |name: String, what: Vec<String>| {
        if !what.is_empty() {
            failures.push(format!("{name}:\n    {}", what.join("\n    ")));
        }
    };

    // Links, by their text; a link of links.txt with no outcome (or the reverse) fails too.
    let recorded: Vec<&Value> = expected["links"].as_array().unwrap().iter().collect();
    let by_link = |link: &str| recorded.iter().find(|e| text(e, "link") == link).copied();
    let lines = links();
    for (line, link) in &lines {
        let name = format!("fixtures/links.txt:{line} ({})", clip(link));
        let Some(want) = by_link(link) else {
            fail(
                name,
                vec![
                    "no outcome in expected.json (run scripts/fixtures.sh for a new fixture)"
                        .into(),
                ],
            );
            continue;
        };
        match strict(link) {
            Ok(recipe) => fail(name.clone(), differences(&recipe, want)),
            Err(why) => fail(name.clone(), vec![why]),
        }
        let panels = want["panels"].as_array().map_or(&[][..], Vec::as_slice);
        let setups = compare::read(link).map_or_else(Vec::new, |r| r.setups);
        if setups.len() != panels.len() {
            fail(
                name.clone(),
                vec![format!(
                    "{} panels, recorded {}",
                    setups.len(),
                    panels.len()
                )],
            );
        }
        for (i, (setup, want)) in setups.iter().zip(panels).enumerate() {
            let what = match strict(&setup.query()) {
                Ok(recipe) => differences(&recipe, want),
                Err(why) => vec![why],
            };
            fail(format!("{name}, panel {}", i + 1), what);
        }
    }
    for e in &recorded {
        if !lines.iter().any(|(_, l)| l == text(e, "link")) {
            fail(
                format!("expected.json link {}", clip(text(e, "link"))),
                vec!["is in no line of links.txt".into()],
            );
        }
    }

    // Run descriptions and world files, by file name.
    for (kind, dir) in [("recipes", "recipes"), ("worlds", "worlds")] {
        let files = json_files(dir);
        let named: BTreeSet<String> = entries(&expected, kind)
            .iter()
            .map(|(f, _)| f.to_string())
            .collect();
        for f in files.symmetric_difference(&named) {
            fail(
                format!("fixtures/{dir}/{f}"),
                vec!["is a file without an outcome in expected.json, or the reverse".into()],
            );
        }
    }
    for (file, want) in entries(&expected, "recipes") {
        let name = format!("fixtures/recipes/{file}");
        let what = match Recipe::from_json(&read(&format!("recipes/{file}"))) {
            Ok(recipe) => differences(&recipe, want),
            Err(e) => vec![format!("is refused: {e}")],
        };
        fail(name, what);
    }
    for (file, want) in entries(&expected, "worlds") {
        let name = format!("fixtures/worlds/{file}");
        let spec = WorldSpec::from_json(&read(&format!("worlds/{file}")));
        let world = spec.and_then(|s| World::new(s.clone()).map(|w| (s, w)));
        let what = match world {
            Err(e) => vec![format!("is refused: {e}")],
            Ok((spec, world)) => {
                let mut what = Vec::new();
                if spec.to_json() != text(want, "world") {
                    what.push(format!(
                        "reads as {}\n      recorded {}",
                        spec.to_json(),
                        text(want, "world")
                    ));
                }
                let j = optimal_return(&world);
                let recorded = text(want, "optimal_return");
                if j.to_bits() != number(recorded).to_bits() {
                    what.push(format!("J* is {j:?}, recorded {recorded}"));
                }
                what
            }
        };
        fail(name, what);
    }

    let counts = [
        lines.len(),
        entries(&expected, "recipes").len(),
        entries(&expected, "worlds").len(),
    ];
    assert!(
        counts.iter().all(|&n| n >= 10),
        "a corpus, not a few: {counts:?} links, run descriptions, world files"
    );
    assert!(
        failures.is_empty(),
        "{} fixtures differ from fixtures/expected.json (scripts/fixtures.sh recorded it; rerun it only if the change is meant):\n{}",
        failures.len(),
        failures.join("\n")
    );
}
