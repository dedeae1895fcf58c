//! Worlds and run descriptions read from text: every refusal names what was wrong.

use pglab_core::{Error, Recipe, World, WorldSpec};

fn world_error(text: &str) -> String {
    match WorldSpec::from_json(text).and_then(World::new) {
        Ok(_) => panic!("accepted a bad world: {text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_worlds_are_refused_naming_the_field() {
    let base = r#""start": [4, 0], "gamma": 0.9, "terminals": [{"at": [0, 4], "reward": 1, "name": "goal"}]"#;
    let cases = [
        // (world text, words the message must contain)
        (format!(r#"{{"rows": 0, "cols": 5, {base}}}"#), "rows"),
        (format!(r#"{{"rows": 101, "cols": 5, {base}}}"#), "rows"),
        (r#"{"rows": 5, "cols": 5, "start": [4, 0], "gamma": 0, "terminals": [{"at": [0, 4], "reward": 1}]}"#.to_string(), "gamma"),
        (r#"{"rows": 5, "cols": 5, "start": [4, 0], "gamma": 1.5, "terminals": [{"at": [0, 4], "reward": 1}]}"#.to_string(), "gamma"),
        (r#"{"rows": 5, "cols": 5, "start": [4, 0], "gamma": 0.9, "terminals": []}"#.to_string(), "terminal"),
        (format!(r#"{{"rows": 5, "cols": 5, {base}, "walls": [[4, 0]]}}"#), "start"),
        (format!(r#"{{"rows": 5, "cols": 5, {base}, "walls": [[0, 4]]}}"#), "terminals[0]"),
        (format!(r#"{{"rows": 5, "cols": 5, {base}, "walls": [[1, 1], [1, 1]]}}"#), "walls[1]"),
        (format!(r#"{{"rows": 5, "cols": 5, {base}, "swapped": [[9, 9]]}}"#), "swapped[0]"),
        (format!(r#"{{"rows": 5, "cols": 5, {base}, "colour": "red"}}"#), "colour"),
        (format!(r#"{{"rows": 5, "cols": 5, {base}, "step_reward": "x"}}"#), "step_reward"),
        (r#"{"rows": 5, "cols": 5, "gamma": 0.9, "terminals": [{"at": [0, 4], "reward": 1}]}"#.to_string(), "start"),
        ("[1, 2]".to_string(), "object"),
        ("{\"rows\": ".to_string(), "line 1"),
    ];
    for (text, word) in cases {
        let msg = world_error(&text);
        assert!(
            msg.contains(word),
            "{text}\n  -> {msg}\n  should name {word}"
        );
        assert!(msg.len() < 300, "{msg}");
    }
}

#[test]
fn gamma_one_needs_every_cell_to_reach_a_terminal() {
    // A cell boxed in by walls at (0, 0) can never finish: the message names it.
    let text = r#"{"rows": 3, "cols": 3, "start": [2, 2], "gamma": 1, "step_reward": -1,
        "terminals": [{"at": [2, 0], "reward": 0, "name": "goal"}], "walls": [[0, 1], [1, 0]]}"#;
    let msg = world_error(text);
    assert!(msg.contains("(0, 0)"), "{msg}");
    // The same world with gamma < 1 is fine (J is finite).
    assert!(World::new(
        WorldSpec::from_json(&text.replace("\"gamma\": 1", "\"gamma\": 0.9")).unwrap()
    )
    .is_ok());
}

#[test]
fn bad_run_descriptions_are_refused_naming_the_field() {
    let cases = [
        (r#"{"preset": "nope"}"#, "nope"),
        (r#"{"features": "pixels"}"#, "features"),
        (r#"{"start": {"alpha": -1}}"#, "alpha"),
        (r#"{"start": {"episodes": 1.5}}"#, "episodes"),
        (r#"{"start": {"speed": 3}}"#, "speed"),
        (
            r#"{"steps": 5, "changes": [{"step": 6, "alpha": 3}]}"#,
            "changes[0].step",
        ),
        (
            r#"{"steps": 5, "changes": [{"step": 1, "colour": 3}]}"#,
            "colour",
        ),
        (
            r#"{"steps": 5, "changes": [{"step": 3, "alpha": 3}, {"step": 1, "alpha": 4}]}"#,
            "increasing",
        ),
        (r#"{"world": {"rows": 5}}"#, "missing"),
        (r#"{"steps": 1e9}"#, "steps"),
    ];
    for (text, word) in cases {
        let msg = match Recipe::from_json(text) {
            Ok(_) => panic!("accepted {text}"),
            Err(e) => e.to_string(),
        };
        assert!(msg.contains(word), "{text} -> {msg}");
    }
    assert!(matches!(Recipe::from_json("{}"), Ok(r) if r.steps == 0));
    assert!(matches!(Recipe::from_json("x"), Err(Error::Parse { .. })));
}

#[test]
fn links_are_read_leniently_with_a_notice_per_ignored_part() {
    let read = Recipe::from_query(
        "?preset=reinforce&alpha=abc&k=0x10&colour=red&world=%7B%22rows%22%3A0%7D&changes=1:constructor=1;2:reset;x;9:alpha=3&steps=4&seed=%E0%A4%A",
        &[],
        100_000,
    );
    let r = read.recipe.expect("the link names a run");
    let notices = read.notices.join("\n");
    for word in [
        "alpha=abc",
        "k=0x10",
        "colour",
        "world",
        "constructor",
        "ignored the change x",
        "9:alpha=3",
        "percent",
    ] {
        assert!(notices.contains(word), "no notice names {word}:\n{notices}");
    }
    // The bad values kept the preset's.
    let p = pglab_core::preset("reinforce").unwrap();
    assert_eq!(r.start, p.settings);
    assert_eq!(r.changes, vec![(2, pglab_core::Edit::Reset)]);
    assert_eq!(r.steps, 4);
    // A link of nothing of ours is no run; a huge step count is capped with a notice.
    assert!(Recipe::from_query("utm=1", &[], 10).recipe.is_none());
    let capped = Recipe::from_query("steps=1000000", &[], 10);
    assert_eq!(capped.recipe.unwrap().steps, 10);
    assert!(capped.notices[0].contains("stopped at 10"));
    assert_eq!(capped.ignored, 1);
    assert_eq!(read.ignored, read.notices.len());
    let good = Recipe::from_query("preset=reinforce&compare=a,b&steps=3", &["compare"], 10);
    assert_eq!((good.ignored, good.notices.len()), (0, 0));
}

#[test]
fn a_link_of_many_bad_parts_keeps_twenty_notices_and_counts_the_rest() {
    // 140,000 distinct unknown keys (issue 28: read in 20 s and shown as a 6 MB notice).
    let keys: Vec<String> = (0..140_000).map(|i| format!("q{i}")).collect();
    let q = format!("preset=reinforce&alpha=3&{}", keys.join("&"));
    let read = Recipe::from_query(&q, &[], 1_000_000);
    let r = read.recipe.expect("the link names a run");
    assert_eq!(r.start.alpha, 3.0, "the good parts are read");
    assert_eq!(
        read.notices.len(),
        pglab_core::simulation::recipe::MAX_NOTICES + 1
    );
    assert_eq!(read.notices[0], "ignored q0=: not a setting of a pglab run");
    assert_eq!(
        read.notices[19],
        "ignored q19=: not a setting of a pglab run"
    );
    assert_eq!(
        read.notices[20],
        "and 139980 more parts of the link ignored"
    );
    // ... and every one is counted, for a reader that refuses them all.
    assert_eq!(read.ignored, 140_000);
    // A key given twice, far apart: the last wins, and the first notice says so.
    let twice = format!("alpha=2&{}&alpha=5", keys[..1000].join("&"));
    let read = Recipe::from_query(&twice, &[], 10);
    assert_eq!(read.recipe.unwrap().start.alpha, 5.0);
    assert_eq!(read.notices[0], "alpha was given twice; the last is used");
    // One more than fits: counted in the singular.
    let q = (0..21)
        .map(|i| format!("z{i}"))
        .collect::<Vec<_>>()
        .join("&")
        + "&steps=1";
    let read = Recipe::from_query(&q, &[], 10);
    assert_eq!(
        read.notices.last().unwrap(),
        "and 1 more part of the link ignored"
    );
}
