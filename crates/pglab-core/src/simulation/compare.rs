//! The side-by-side view's part of a link: `compare=SETUP,SETUP,...`, one setup per panel (at
//! most [`MAX_PANELS`]), each `PRESET~KEY:VALUE~KEY:VALUE`: a preset and the link keys that
//! differ from it (`steps` and `changes` among them). Every part is percent-encoded as
//! `encodeURIComponent` does, `~` too, so the separators never occur inside one. A panel's
//! run is the link of its setup ([`Setup::query`], read by [`crate::Recipe::from_query`]),
//! so `pglab run --link L --panel N` replays panel N of a page's link.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Most panels the side-by-side view shows.
pub const MAX_PANELS: usize = 4;
/// The link key of the side-by-side part.
pub const LINK_KEY: &str = "compare";
/// At most this much of a refused part is quoted in a notice.
const QUOTE: usize = 40;

/// One panel's setup: its preset and the link keys (with their values) that differ from it.
/// As JSON (the page's shape): `{"preset": P, "knobs": [[KEY, VALUE], ...]}`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(expecting = "a setup {preset, knobs: [[KEY, VALUE], ...]}")]
pub struct Setup {
    /// The preset's name (the core judges it when the panel's run is read).
    pub preset: String,
    /// `(key, value)` in the order given, e.g. `("critic", "incompatible")`.
    pub knobs: Vec<(String, String)>,
}

/// The setups a link names, and what of its `compare` part was not well formed (as JSON,
/// what the page's `readCompare` returns: `{setups, notices}`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct CompareRead {
    /// At most [`MAX_PANELS`] setups.
    pub setups: Vec<Setup>,
    /// One sentence per part left out.
    pub notices: Vec<String>,
}

impl Setup {
    /// This panel's run as a link query of its own: `preset=P&KEY=VALUE...`.
    pub fn query(&self) -> String {
        let mut parts = Vec::with_capacity(1 + self.knobs.len());
        if !self.preset.is_empty() {
            parts.push(format!("preset={}", component(&self.preset)));
        }
        for (k, v) in &self.knobs {
            parts.push(format!("{}={}", component(k), component(v)));
        }
        parts.join("&")
    }
}

/// `encodeURIComponent`: every byte but `A-Z a-z 0-9 - _ . ! * ' ( )` as `%XX`, and `~` too.
fn component(text: &str) -> String {
    crate::simulation::recipe::percent_encode(text, |b| {
        b.is_ascii_alphanumeric()
            || matches!(b, b'-' | b'_' | b'.' | b'!' | b'*' | b'\'' | b'(' | b')')
    })
}

/// `decodeURIComponent`: `%XX` as a byte (a `+` stays a `+`); `None` on a malformed escape or
/// bad UTF-8.
fn decode(text: &str) -> Option<String> {
    crate::simulation::recipe::percent_decode(text, false)
}

fn quote(s: &str) -> String {
    s.chars().take(QUOTE).collect()
}

/// The `compare=...` part of a link for these setups.
pub fn write(setups: &[Setup]) -> String {
    let panels: Vec<String> = setups
        .iter()
        .map(|s| {
            let mut parts = vec![component(&s.preset)];
            parts.extend(
                s.knobs
                    .iter()
                    .map(|(k, v)| format!("{}:{}", component(k), component(v))),
            );
            parts.join("~")
        })
        .collect();
    format!("{LINK_KEY}={}", panels.join(","))
}

/// The setups a link query's `compare` part names (with or without the leading `?`), or
/// `None` when it has none. What is not well formed is left out and named in `notices`; the
/// values are judged when each panel's run is read.
pub fn read(query: &str) -> Option<CompareRead> {
    let query = query.strip_prefix('?').unwrap_or(query);
    let prefix = format!("{LINK_KEY}=");
    let raw = query.split('&').find(|p| p.starts_with(&prefix))?;
    let mut notices = Vec::new();
    let decode_or_say = |x: &str, notices: &mut Vec<String>| {
        let d = decode(x);
        if d.is_none() {
            notices.push(format!(
                "ignored {}: it is not valid percent-encoding",
                quote(x)
            ));
        }
        d
    };
    let mut setups = Vec::new();
    for token in raw[prefix.len()..].split(',').filter(|t| !t.is_empty()) {
        let mut items = token.split('~');
        let Some(preset) = decode_or_say(items.next().unwrap_or(""), &mut notices) else {
            continue;
        };
        let mut knobs = Vec::new();
        for item in items {
            let Some((k, v)) = item.split_once(':') else {
                notices.push(format!(
                    "ignored {}: a panel's setting is KEY:VALUE",
                    quote(item)
                ));
                continue;
            };
            let (Some(k), Some(v)) = (
                decode_or_say(k, &mut notices),
                decode_or_say(v, &mut notices),
            ) else {
                continue;
            };
            knobs.push((k, v));
        }
        setups.push(Setup { preset, knobs });
    }
    if setups.len() > MAX_PANELS {
        notices.push(format!(
            "the link names {} panels; the first {MAX_PANELS} are shown",
            setups.len()
        ));
        setups.truncate(MAX_PANELS);
    }
    Some(CompareRead { setups, notices })
}

/// Setups from JSON text: an array (at most [`MAX_PANELS`]) of [`Setup`]s.
pub fn setups_from_json(text: &str) -> Result<Vec<Setup>> {
    let what = "the side-by-side setups";
    let setups: Vec<crate::text::Object<Setup>> = crate::text::read_json(text, what)?;
    let setups: Vec<Setup> = setups.into_iter().map(|s| s.0).collect();
    if setups.len() > MAX_PANELS {
        return Err(Error::Parse {
            what: what.to_string(),
            why: format!("{} setups; at most {MAX_PANELS}", setups.len()),
        });
    }
    Ok(setups)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup(preset: &str, knobs: &[(&str, &str)]) -> Setup {
        Setup {
            preset: preset.into(),
            knobs: knobs.iter().map(|&(k, v)| (k.into(), v.into())).collect(),
        }
    }

    #[test]
    fn a_page_link_reads_into_its_panels_runs() {
        let read = read("?preset=true-gradient&compare=reinforce~baseline:off~steps:15,compatible-critic~steps:15~changes:10:critic=incompatible").unwrap();
        assert_eq!(read.notices, Vec::<String>::new());
        assert_eq!(read.setups.len(), 2);
        assert_eq!(
            read.setups[0].query(),
            "preset=reinforce&baseline=off&steps=15"
        );
        // The value keeps its own colons and equals signs (split at the first colon only).
        assert_eq!(
            read.setups[1].query(),
            "preset=compatible-critic&steps=15&changes=10%3Acritic%3Dincompatible"
        );
        assert!(super::read("preset=x").is_none());
    }

    #[test]
    fn writing_escapes_the_separators_and_reads_back() {
        let s = vec![
            setup("a~b", &[("k", "1,2:3~4 5&6=7+8")]),
            setup("true-gradient", &[]),
        ];
        let link = write(&s);
        // As encodeURIComponent with ~ escaped (the page's links stay as they were).
        assert_eq!(
            link,
            "compare=a%7Eb~k:1%2C2%3A3%7E4%205%266%3D7%2B8,true-gradient"
        );
        assert_eq!(read(&link).unwrap().setups, s);
    }

    #[test]
    fn what_is_not_well_formed_is_named() {
        let read = read("compare=%E0%A4%A~k:v,reinforce~nokey~alpha:%zz,a,b,c,d,e").unwrap();
        let n = read.notices.join("\n");
        assert!(
            n.contains("ignored %E0%A4%A: it is not valid percent-encoding"),
            "{n}"
        );
        assert!(
            n.contains("ignored nokey: a panel's setting is KEY:VALUE"),
            "{n}"
        );
        assert!(
            n.contains("ignored %zz: it is not valid percent-encoding"),
            "{n}"
        );
        assert!(
            n.contains("the link names 6 panels; the first 4 are shown"),
            "{n}"
        );
        assert_eq!(read.setups.len(), 4);
        assert_eq!(read.setups[0], setup("reinforce", &[]));
    }

    #[test]
    fn setups_come_and_go_as_json() {
        let s = vec![setup("reinforce", &[("baseline", "off")]), setup("x", &[])];
        let text = crate::text::write_json(&s);
        assert_eq!(
            text,
            r#"[{"preset":"reinforce","knobs":[["baseline","off"]]},{"preset":"x","knobs":[]}]"#
        );
        assert_eq!(setups_from_json(&text).unwrap(), s);
        for bad in [
            "{}",
            "[1]",
            r#"[{"preset":1,"knobs":[]}]"#,
            r#"[{"preset":"a","knobs":[["k"]]}]"#,
            "[{},{},{},{},{}]",
        ] {
            assert!(setups_from_json(bad).is_err(), "{bad}");
        }
    }
}
