//! The run description: world, features, starting settings, every timed edit (knob changes
//! and resets) and the number of steps. Replaying it rebuilds the run bit for bit; it is what
//! permalinks, `pglab run --recipe/--link` and (later) a timeline stand on.
//!
//! Two codecs, both here so the page and the command line share them:
//! - JSON: `{"preset", "world", "features", "start": {knob: value}, "changes": [{"step", knob: value}
//!   or {"step", "reset": true}], "steps"}`; `world` is a built-in name or a world object.
//! - the link query: `preset=..&world=..&features=..&critic=..&alpha=..&steps=N&changes=12:baseline=off;20:reset`.
//!   Settings equal to the preset's (or, without one, the defaults) are left out. `world` is a
//!   built-in name or a [`crate::world::code`] (JSON is read too).

use crate::error::{Error, Result};
use crate::policy::features::FeatureSet;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};

use crate::error::clip;
use crate::settings::preset::{preset, Preset};
use crate::settings::{value_text, Change, Knob, Settings, Value, LIVE_KNOBS};
use crate::world::WorldSpec;

/// Longest replay accepted.
pub const MAX_REPLAY_STEPS: u64 = 1_000_000;
/// Most timed edits a run description may hold.
pub(crate) const MAX_CHANGES: usize = 100_000;
/// Longest link query read.
pub const MAX_QUERY_BYTES: usize = 1 << 20;

/// Most notices a link read keeps; the rest are counted in one more ("and N more").
pub const MAX_NOTICES: usize = 20;

/// The notices of one read, kept to [`MAX_NOTICES`] and the rest counted, so a link of a
/// hundred thousand bad parts costs no more than its length to read and to show.
#[derive(Default)]
struct Notices {
    kept: Vec<String>,
    more: usize,
}

impl Notices {
    fn push(&mut self, notice: String) {
        if self.kept.len() < MAX_NOTICES {
            self.kept.push(notice);
        } else {
            self.more += 1;
        }
    }

    /// How many notices there were in all, kept or counted.
    fn total(&self) -> usize {
        self.kept.len() + self.more
    }

    fn finish(mut self) -> Vec<String> {
        if self.more > 0 {
            self.kept.push(format!(
                "and {} more part{} of the link ignored",
                self.more,
                if self.more == 1 { "" } else { "s" }
            ));
        }
        self.kept
    }
}

/// The keys of a link besides the knobs' own ([`crate::settings::KnobSpec::key`]).
pub const LINK_KEYS: [&str; 5] = ["preset", "world", "features", "steps", "changes"];

/// A timed edit of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Edit {
    /// A knob set to a value.
    Set(Change),
    /// theta back to 0, the step count to 0, the generator to the start of its seed.
    Reset,
}

/// A replayable description of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    /// The preset the run was loaded from, if any (it names the story, and supplies the
    /// values a description leaves out).
    pub preset: Option<&'static str>,
    /// The world.
    pub world: WorldSpec,
    /// The policy's features.
    pub features: FeatureSet,
    /// The settings at the start.
    pub start: Settings,
    /// Edits in the order made, each with the number of steps taken before it (counted from
    /// the start of the run, across resets).
    pub changes: Vec<(u64, Edit)>,
    /// Steps taken in all.
    pub steps: u64,
}

/// What reading a link gave: the run (when the query names one) and a notice per part ignored.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkRead {
    /// The run description, `None` when the query holds no key of ours.
    pub recipe: Option<Recipe>,
    /// One sentence per ignored part: what it was and why (the first [`MAX_NOTICES`], then
    /// one that counts the rest).
    pub notices: Vec<String>,
    /// How many parts were ignored in all (`notices` keeps the first [`MAX_NOTICES`]): 0 for
    /// a link that applies whole, which a strict reader such as `pglab run --link` requires.
    pub ignored: usize,
}

fn bad(what: &str, why: String) -> Error {
    Error::Parse {
        what: what.to_string(),
        why,
    }
}

impl Recipe {
    /// A run of `preset` (or of the defaults on the classic world) with no steps.
    pub fn fresh(preset: Option<&'static Preset>) -> Self {
        match preset {
            Some(p) => Recipe {
                preset: Some(p.name),
                // Every preset names a built-in world (a test checks it).
                world: WorldSpec::builtin(p.world).unwrap_or_else(|_| WorldSpec::classic()),
                features: p.features,
                start: p.settings,
                changes: Vec::new(),
                steps: 0,
            },
            None => Recipe {
                preset: None,
                world: WorldSpec::classic(),
                features: FeatureSet::Tabular,
                start: Settings::default(),
                changes: Vec::new(),
                steps: 0,
            },
        }
    }

    /// The recommended run of built-in world `name` ([`crate::settings::gallery::Recommended`]), no
    /// steps and no preset: what choosing that world starts (the page's World menu,
    /// `pglab run --world NAME` without `--preset`). Its link names the world and every
    /// setting that differs from the defaults, so it replays the same anywhere.
    pub fn recommended(name: &str) -> Result<Self> {
        let world = WorldSpec::builtin(name)?;
        let rec =
            crate::settings::gallery::recommended(name).ok_or_else(|| Error::InvalidSetting {
                name: "world",
                expected: "a built-in world",
                got: format!("'{}'", clip(name)),
            })?;
        Ok(Recipe {
            preset: None,
            world,
            features: rec.features,
            start: rec.settings(),
            changes: Vec::new(),
            steps: 0,
        })
    }

    /// A new run from theta = 0 that changes this run's world to `world` (a built-in name,
    /// or a world file's JSON text starting with `{`), as choosing a world means: a built-in
    /// world brings its recommended run ([`Recipe::recommended`]); a world of its own (the
    /// editor's, a file's) keeps this run's preset, features and `settings` (the settings
    /// now, which may differ from the run's start).
    pub fn with_world(&self, settings: Settings, world: &str) -> Result<Self> {
        if !world.starts_with('{') {
            return Recipe::recommended(world);
        }
        Ok(Recipe {
            world: WorldSpec::from_json(world)?,
            ..self.restarted(settings)
        })
    }

    /// A new run from theta = 0 with this run's preset, world and features and `settings`
    /// at the start: no edits, no steps.
    pub fn restarted(&self, settings: Settings) -> Self {
        Recipe {
            start: settings,
            changes: Vec::new(),
            steps: 0,
            ..self.clone()
        }
    }

    /// Check the settings, the order of the edits and the bounds of the step count.
    pub fn validate(&self) -> Result<()> {
        self.start.validate()?;
        if self.steps > MAX_REPLAY_STEPS {
            return Err(Error::InvalidSetting {
                name: "steps",
                expected: "a whole number from 0 to 1000000",
                got: self.steps.to_string(),
            });
        }
        if self.changes.len() > MAX_CHANGES {
            return Err(Error::InvalidSetting {
                name: "changes",
                expected: "at most 100000 edits",
                got: self.changes.len().to_string(),
            });
        }
        let mut last = 0;
        for &(step, edit) in &self.changes {
            if step < last || step > self.steps {
                return Err(Error::InvalidSetting {
                    name: "changes",
                    expected: "steps in increasing order, none after the step count",
                    got: step.to_string(),
                });
            }
            if let Edit::Set(c) = edit {
                Change::new(c.knob(), c.value())?;
            }
            last = step;
        }
        Ok(())
    }

    /// What a missing field falls back to: the preset's values, or the defaults.
    fn base(&self) -> Recipe {
        Recipe::fresh(self.preset.and_then(|name| preset(name).ok()))
    }

    // ---- JSON ----

    /// The description as compact JSON text (every start setting written, so it stands
    /// alone; see [`Recipe`]'s `Serialize`).
    pub fn to_json(&self) -> String {
        crate::text::write_json(self)
    }

    /// Read a description from JSON text. Strict: any unknown key or bad value is an error
    /// that names it. Start settings left out take the preset's values (or the defaults).
    pub fn from_json(text: &str) -> Result<Self> {
        let file: crate::text::Object<RecipeFile> = crate::text::read_json(text, WHAT)?;
        file.0.recipe()
    }

    // ---- link query ----

    /// The link query of this run. Settings equal to what a reader would assume (the
    /// preset's, or the defaults) are left out; the step count is always written.
    pub fn to_query(&self) -> String {
        let base = self.base();
        let mut parts: Vec<String> = Vec::new();
        if let Some(p) = self.preset {
            parts.push(format!("preset={p}"));
        }
        if self.world != base.world {
            // A built-in world by name, any other by its compact code (a 100 x 100 maze
            // stays under 2,000 characters; as JSON it would be 40 KB).
            let w = match self.world.builtin_name() {
                Some(name) => name.to_string(),
                None => crate::world::code::encode(&self.world),
            };
            parts.push(format!("world={}", encode(&w)));
        }
        if self.features != base.features {
            parts.push(format!("features={}", self.features.name()));
        }
        for k in LIVE_KNOBS {
            let v = self.start.get(k);
            if v != base.start.get(k) {
                parts.push(format!("{}={}", k.spec().key, encode(&value_text(v))));
            }
        }
        parts.push(format!("steps={}", self.steps));
        if !self.changes.is_empty() {
            let items: Vec<String> = self
                .changes
                .iter()
                .map(|&(step, edit)| match edit {
                    Edit::Set(c) => format!("{step}:{}={}", c.knob().spec().key, encode(&c.text())),
                    Edit::Reset => format!("{step}:reset"),
                })
                .collect();
            parts.push(format!("changes={}", items.join(";")));
        }
        parts.join("&")
    }

    /// Read a link query (with or without the leading `?`). Lenient, as a page must be: an
    /// unknown key, a bad value or a bad change is left out and described in a notice, and
    /// the field keeps the preset's value. `known` are keys the host page reads itself;
    /// `max_steps` caps the replay (a notice says so).
    pub fn from_query(query: &str, known: &[&str], max_steps: u64) -> LinkRead {
        let mut notices = Notices::default();
        let query = query.strip_prefix('?').unwrap_or(query);
        if query.len() > MAX_QUERY_BYTES {
            notices.push(format!(
                "the link is {} bytes long; links longer than {MAX_QUERY_BYTES} are not read",
                query.len()
            ));
            return LinkRead {
                recipe: None,
                ignored: notices.total(),
                notices: notices.finish(),
            };
        }
        // Decode every pair first; the last of a repeated key wins (with a notice). The pairs
        // in order, a repeated key's earlier place emptied, and where each key is (a B-tree,
        // not a hash: no OS entropy in the core): n log n in the number of keys, not n^2.
        let mut pairs: Vec<Option<(String, String)>> = Vec::new();
        let mut at: std::collections::BTreeMap<String, usize> = std::collections::BTreeMap::new();
        for part in query.split('&').filter(|p| !p.is_empty()) {
            let (k, v) = part.split_once('=').unwrap_or((part, ""));
            let (Some(k), Some(v)) = (decode(k), decode(v)) else {
                notices.push(format!(
                    "ignored {}: it is not valid percent-encoding",
                    clip(part)
                ));
                continue;
            };
            if let Some(&i) = at.get(&k) {
                notices.push(format!("{} was given twice; the last is used", clip(&k)));
                pairs[i] = None;
            }
            at.insert(k.clone(), pairs.len());
            pairs.push(Some((k, v)));
        }
        let pairs: Vec<(String, String)> = pairs.into_iter().flatten().collect();
        let ours = |k: &str| LINK_KEYS.contains(&k) || Knob::from_key(k).is_some();
        for (k, v) in &pairs {
            if !ours(k) && !known.contains(&k.as_str()) {
                notices.push(format!(
                    "ignored {}={}: not a setting of a pglab run",
                    clip(k),
                    clip(v)
                ));
            }
        }
        if !pairs.iter().any(|(k, _)| ours(k)) {
            return LinkRead {
                recipe: None,
                ignored: notices.total(),
                notices: notices.finish(),
            };
        }
        let by_key: std::collections::BTreeMap<&str, &str> = pairs
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        let get = |key: &str| by_key.get(key).copied();

        let preset = match get("preset") {
            None => None,
            Some(name) => match preset(name) {
                Ok(p) => Some(p),
                Err(e) => {
                    notices.push(format!("ignored preset={}: {e}", clip(name)));
                    None
                }
            },
        };
        let mut r = Recipe::fresh(preset);
        if let Some(w) = get("world") {
            let spec = if w.starts_with('{') {
                WorldSpec::from_json(w)
            } else if w.starts_with(crate::world::code::PREFIX) {
                crate::world::code::decode(w)
            } else {
                WorldSpec::builtin(w)
            };
            match spec.and_then(|s| crate::world::World::new(s.clone()).map(|_| s)) {
                Ok(s) => r.world = s,
                Err(e) => notices.push(format!("ignored world: {e}")),
            }
        }
        if let Some(f) = get("features") {
            match FeatureSet::from_name(f) {
                Ok(f) => r.features = f,
                Err(e) => notices.push(format!("ignored features={}: {e}", clip(f))),
            }
        }
        for k in LIVE_KNOBS {
            if let Some(text) = get(k.spec().key) {
                match Change::parse(k, text) {
                    Ok(c) => {
                        r.start.apply(c);
                    }
                    Err(e) => notices.push(format!("ignored {}={}: {e}", k.spec().key, clip(text))),
                }
            }
        }
        if let Some(text) = get("steps") {
            match crate::settings::parse_whole(text) {
                Some(n) if n as u64 <= MAX_REPLAY_STEPS => r.steps = n as u64,
                _ => notices.push(format!(
                    "ignored steps={}: steps must be a whole number from 0 to {MAX_REPLAY_STEPS}",
                    clip(text)
                )),
            }
        }
        if r.steps > max_steps {
            notices.push(format!(
                "steps={} is more than this page replays at once; it stopped at {max_steps}",
                r.steps
            ));
            r.steps = max_steps;
        }
        if let Some(list) = get("changes") {
            let mut last = 0;
            for item in list.split(';').map(str::trim).filter(|t| !t.is_empty()) {
                if r.changes.len() == MAX_CHANGES {
                    notices.push(format!("only the first {MAX_CHANGES} changes were used"));
                    break;
                }
                match link_edit(item) {
                    Ok((at, _)) if at < last => notices.push(format!(
                        "ignored the change {}: changes must come in step order",
                        clip(item)
                    )),
                    Ok((at, _)) if at > r.steps => notices.push(format!(
                        "ignored the change {}: it comes after the last step ({})",
                        clip(item),
                        r.steps
                    )),
                    Ok((at, edit)) => {
                        last = at;
                        r.changes.push((at, edit));
                    }
                    Err(why) => notices.push(format!("ignored the change {}: {why}", clip(item))),
                }
            }
        }
        LinkRead {
            recipe: Some(r),
            ignored: notices.total(),
            notices: notices.finish(),
        }
    }
}

fn knob_names() -> String {
    LIVE_KNOBS
        .iter()
        .map(|k| k.spec().name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// `STEP:KEY=VALUE` or `STEP:reset`.
fn link_edit(item: &str) -> std::result::Result<(u64, Edit), String> {
    const SHAPE: &str = "expected STEP:KEY=VALUE or STEP:reset, e.g. 30:critic=compatible";
    let (at, what) = item.split_once(':').ok_or(SHAPE)?;
    let at = crate::settings::parse_whole(at).ok_or(SHAPE)? as u64;
    if what == "reset" {
        return Ok((at, Edit::Reset));
    }
    let (key, value) = what.split_once('=').ok_or(SHAPE)?;
    let knob = Knob::from_key(key).ok_or_else(|| {
        format!(
            "{} cannot change mid-run (one of {}, or reset)",
            clip(key),
            LIVE_KNOBS
                .iter()
                .map(|k| k.spec().key)
                .collect::<Vec<_>>()
                .join(", ")
        )
    })?;
    Change::parse(knob, value)
        .map(|c| (at, Edit::Set(c)))
        .map_err(|e| e.to_string())
}

const WHAT: &str = "the run description";

/// The JSON form: `{"preset", "world", "features", "start": {knob: value}, "changes":
/// [{"step", knob: value} or {"step", "reset": true}], "steps"}`, every key written, `world`
/// a built-in name or a world object ([`WorldSpec`]'s format), a knob's value its name, switch
/// or number.
impl Serialize for Recipe {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        /// `{knob: value}` for every live knob, in the table's order.
        struct Start<'a>(&'a Settings);
        impl Serialize for Start<'_> {
            fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
                let mut m = s.serialize_map(Some(LIVE_KNOBS.len()))?;
                for &k in &LIVE_KNOBS {
                    m.serialize_entry(k.spec().name, &self.0.get(k))?;
                }
                m.end()
            }
        }
        /// `{"step": N, knob: value}` or `{"step": N, "reset": true}`.
        struct At(u64, Edit);
        impl Serialize for At {
            fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
                let mut m = s.serialize_map(Some(2))?;
                m.serialize_entry("step", &self.0)?;
                match self.1 {
                    Edit::Set(c) => m.serialize_entry(c.knob().spec().name, &c.value())?,
                    Edit::Reset => m.serialize_entry("reset", &true)?,
                }
                m.end()
            }
        }
        let mut m = s.serialize_map(Some(6))?;
        m.serialize_entry("preset", &self.preset)?;
        match self.world.builtin_name() {
            Some(name) => m.serialize_entry("world", name)?,
            None => m.serialize_entry("world", &self.world)?,
        }
        m.serialize_entry("features", self.features.name())?;
        m.serialize_entry("start", &Start(&self.start))?;
        let changes: Vec<At> = self.changes.iter().map(|&(n, e)| At(n, e)).collect();
        m.serialize_entry("changes", &changes)?;
        m.serialize_entry("steps", &self.steps)?;
        m.end()
    }
}

/// The JSON form as read: every key optional (a preset's values, or the defaults, fill in).
#[derive(Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a run description {preset, world, features, start, changes, steps}"
)]
struct RecipeFile {
    #[serde(default)]
    preset: Option<String>,
    #[serde(default)]
    world: Option<WorldField>,
    #[serde(default)]
    features: Option<String>,
    #[serde(default)]
    start: Option<Members>,
    #[serde(default)]
    changes: Option<Vec<Members>>,
    #[serde(default)]
    steps: Option<f64>,
}

impl RecipeFile {
    /// The run it describes, judged as the link is: names, values, the order of the edits.
    fn recipe(self) -> Result<Recipe> {
        let preset = self.preset.as_deref().map(preset).transpose()?;
        let mut r = Recipe::fresh(preset);
        match self.world {
            None => {}
            Some(WorldField::Name(name)) => r.world = WorldSpec::builtin(&name)?,
            Some(WorldField::Spec(spec)) => r.world = spec,
        }
        if let Some(name) = &self.features {
            r.features = FeatureSet::from_name(name)?;
        }
        for (k, x) in self.start.map(|m| m.0).unwrap_or_default() {
            let knob = Knob::from_name(&k).ok_or_else(|| {
                bad(
                    WHAT,
                    format!(
                        "start: unknown setting \"{}\" (the settings are {})",
                        clip(&k),
                        knob_names()
                    ),
                )
            })?;
            r.start.apply(change_of(knob, &x, &format!("start.{k}"))?);
        }
        r.steps = match self.steps {
            None => 0,
            Some(x) if x.fract() == 0.0 && (0.0..=MAX_REPLAY_STEPS as f64).contains(&x) => x as u64,
            Some(x) => {
                return Err(bad(
                    WHAT,
                    format!(
                        "steps must be a whole number from 0 to {MAX_REPLAY_STEPS}, got {}",
                        crate::error::number_text(x)
                    ),
                ))
            }
        };
        let changes = self.changes.unwrap_or_default();
        if changes.len() > MAX_CHANGES {
            return Err(bad(
                WHAT,
                format!(
                    "changes holds {} edits; at most {MAX_CHANGES} are read",
                    changes.len()
                ),
            ));
        }
        for (i, item) in changes.into_iter().enumerate() {
            r.changes.push(edit_of(item, i, r.steps)?);
        }
        r.validate().map_err(|e| bad(WHAT, e.to_string()))?;
        Ok(r)
    }
}

/// `world`: a built-in name, or a world object.
enum WorldField {
    Name(String),
    Spec(WorldSpec),
}

impl<'de> Deserialize<'de> for WorldField {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = WorldField;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a built-in world's name or a world object")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<WorldField, E> {
                Ok(WorldField::Name(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                m: A,
            ) -> std::result::Result<WorldField, A::Error> {
                WorldSpec::deserialize(de::value::MapAccessDeserializer::new(m))
                    .map(WorldField::Spec)
            }
        }
        d.deserialize_any(V)
    }
}

/// A knob's value as JSON holds it: a name as a string, a switch as a boolean, a number.
enum Setting {
    Name(String),
    Switch(bool),
    Number(f64),
}

impl<'de> Deserialize<'de> for Setting {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Setting;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a setting's name, switch (true or false) or number")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<Setting, E> {
                Ok(Setting::Name(v.to_string()))
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> std::result::Result<Setting, E> {
                Ok(Setting::Switch(v))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> std::result::Result<Setting, E> {
                Ok(Setting::Number(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<Setting, E> {
                Ok(Setting::Number(v as f64))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<Setting, E> {
                Ok(Setting::Number(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

/// An object of settings (`start`, one of `changes`): its members in the order written, each
/// key once.
struct Members(Vec<(String, Setting)>);

impl<'de> Deserialize<'de> for Members {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Members;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of settings")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut m: A,
            ) -> std::result::Result<Members, A::Error> {
                let mut members: Vec<(String, Setting)> = Vec::new();
                while let Some(key) = m.next_key::<String>()? {
                    if members.iter().any(|(k, _)| *k == key) {
                        return Err(de::Error::custom(format!(
                            "the key \"{}\" appears twice",
                            clip(&key)
                        )));
                    }
                    let value = m.next_value()?;
                    members.push((key, value));
                }
                Ok(Members(members))
            }
        }
        d.deserialize_map(V)
    }
}

/// A knob's value from JSON: a name as a string, a switch as a boolean, a number as a number.
fn change_of(knob: Knob, v: &Setting, what: &str) -> Result<Change> {
    let spec = knob.spec();
    let value = match v {
        Setting::Name(s) => spec
            .parse(s)
            .map_err(|e| bad(WHAT, format!("{what}: {e}")))?,
        Setting::Switch(b) => Value::Switch(*b),
        Setting::Number(x) => Value::Number(*x),
    };
    Change::new(knob, value).map_err(|e| bad(WHAT, format!("{what}: {e}")))
}

/// One element of `changes`: `{"step": N, KNOB: VALUE}` or `{"step": N, "reset": true}`.
fn edit_of(item: Members, i: usize, steps: u64) -> Result<(u64, Edit)> {
    let what = format!("changes[{i}]");
    let shape = || {
        bad(
            WHAT,
            format!("{what} must be {{\"step\": N, SETTING: VALUE}} or {{\"step\": N, \"reset\": true}}"),
        )
    };
    let members = item.0;
    if members.len() != 2 {
        return Err(shape());
    }
    let step = match members.iter().find(|(k, _)| k == "step") {
        Some((_, Setting::Number(x))) if x.fract() == 0.0 && *x >= 0.0 && *x <= steps as f64 => {
            *x as u64
        }
        Some(_) => {
            return Err(bad(
                WHAT,
                format!("{what}.step must be a whole number from 0 to the step count ({steps})"),
            ))
        }
        None => return Err(shape()),
    };
    let (key, v) = members
        .iter()
        .find(|(k, _)| k != "step")
        .ok_or_else(shape)?;
    if key == "reset" {
        return match v {
            Setting::Switch(true) => Ok((step, Edit::Reset)),
            _ => Err(shape()),
        };
    }
    let knob = Knob::from_name(key).ok_or_else(|| {
        bad(
            WHAT,
            format!(
                "{what}: unknown setting \"{}\" (the settings are {}, or reset)",
                clip(key),
                knob_names()
            ),
        )
    })?;
    Ok((
        step,
        Edit::Set(change_of(knob, v, &format!("{what}.{key}"))?),
    ))
}

/// Percent-encode what a query value must not hold raw; `:`, `;`, `,` and `=` stay readable
/// (the reader splits on `&` first, then on the first `=`).
fn encode(text: &str) -> String {
    percent_encode(text, |b| {
        b.is_ascii_alphanumeric()
            || matches!(b, b'-' | b'_' | b'.' | b'~' | b':' | b';' | b',' | b'=')
    })
}

/// Every byte of `text` that `keep` refuses as `%XX` (the link codecs' one encoder).
pub(crate) fn percent_encode(text: &str, keep: impl Fn(u8) -> bool) -> String {
    let mut out = String::with_capacity(text.len());
    for b in text.bytes() {
        if keep(b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// Decode `+` as a space and `%XX` as a byte; `None` on a malformed escape or bad UTF-8.
fn decode(text: &str) -> Option<String> {
    percent_decode(text, true)
}

/// `%XX` as a byte, and `+` as a space when `plus_is_space` (a query value) or as itself (a
/// `decodeURIComponent` part); `None` on a malformed escape or bad UTF-8 (the link codecs'
/// one decoder).
pub(crate) fn percent_decode(text: &str, plus_is_space: bool) -> Option<String> {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'+' if plus_is_space => out.push(b' '),
            b'%' => {
                let hex = b.get(i + 1..i + 3)?;
                let hex = std::str::from_utf8(hex).ok()?;
                if !hex.bytes().all(|c| c.is_ascii_hexdigit()) {
                    return None;
                }
                out.push(u8::from_str_radix(hex, 16).ok()?);
                i += 2;
            }
            c => out.push(c),
        }
        i += 1;
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A huge number in a run description or its world is quoted in exponent form, not as
    /// 309 digits.
    #[test]
    fn a_huge_number_is_quoted_short() {
        for text in [
            r#"{"steps": 1e308}"#,
            r#"{"world": {"rows": 1e308, "cols": 2, "start": [0, 0], "gamma": 0.9, "terminals": []}}"#,
        ] {
            let e = Recipe::from_json(text).unwrap_err().to_string();
            assert!(e.contains("got 1e308"), "{e}");
        }
    }

    #[test]
    fn percent_decoding_is_strict() {
        assert_eq!(decode("a%20b+c").as_deref(), Some("a b c"));
        for bad in ["%", "%E", "%zz", "%E0%A4%A", "%FF"] {
            assert_eq!(decode(bad), None, "{bad}");
        }
        assert_eq!(
            decode(&encode("{\"a\": [1, 2]} \u{e9}")).as_deref(),
            Some("{\"a\": [1, 2]} \u{e9}")
        );
    }
}
