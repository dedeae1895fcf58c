//! Text in and out: the JSON front door of every file format (world files, run descriptions,
//! side-by-side setups, episodes), and the decimal numbers of the link format.
//!
//! The formats themselves are serde types beside what they describe; this module only bounds
//! what hostile text can cost and what serde_json would accept silently. Before anything is
//! built, the text's length and nesting are limited and every number is checked to be one a
//! finite f64 holds as written (serde_json reads `1e-400` as 0). serde_json (float_roundtrip)
//! reads numbers correctly rounded and writes them shortest round-trip, so a value survives
//! the trip bit for bit; [`serde_path_to_error`] names the field a bad value is at.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{clip, Error, Result};

/// Longest JSON text accepted (a 100 x 100 world with every cell listed fits easily).
pub const MAX_JSON_BYTES: usize = 4 << 20;
/// Deepest nesting accepted.
pub(crate) const MAX_DEPTH: usize = 32;

fn bad(what: &str, why: impl Into<String>) -> Error {
    Error::Parse {
        what: what.to_string(),
        why: why.into(),
    }
}

/// Read one JSON document as a `T`; `what` names it in errors ("the world").
pub fn read_json<T: DeserializeOwned>(text: &str, what: &str) -> Result<T> {
    if text.len() > MAX_JSON_BYTES {
        return Err(bad(
            what,
            format!(
                "it is {} bytes; at most {MAX_JSON_BYTES} are read",
                text.len()
            ),
        ));
    }
    // A UTF-8 byte-order mark (some editors write one) is not part of the value.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    scan(text, what)?;
    let mut de = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let why = message(&e.into_inner());
        if path == "." {
            bad(what, why)
        } else {
            bad(what, format!("{path}: {why}"))
        }
    })?;
    de.end().map_err(|e| bad(what, message(&e)))?;
    Ok(value)
}

/// serde_json's message in a reader's words (JSON's keys, not Rust's fields; a type named as
/// a reader knows it) and its place written as the rest of pglab's messages write it.
fn message(e: &serde_json::Error) -> String {
    let text = e.to_string();
    let at = format!(" at line {} column {}", e.line(), e.column());
    let (why, place) = match text.strip_suffix(&at) {
        Some(why) => (why, format!(" (line {}, column {})", e.line(), e.column())),
        None => (text.as_str(), String::new()),
    };
    format!("{}{place}", short(&in_words(why)))
}

/// At most [`MAX_MESSAGE`] characters of serde's words, which quote a value of the wrong type
/// whole (a 4 MB string given for a number would be a 4 MB message).
fn short(why: &str) -> String {
    if why.chars().count() <= MAX_MESSAGE {
        return why.to_string();
    }
    let mut t: String = why.chars().take(MAX_MESSAGE).collect();
    t.push('\u{2026}');
    t
}

/// The longest message [`read_json`] passes on from serde, in characters.
const MAX_MESSAGE: usize = 200;

/// `missing field `k`` as `the key "k" is missing`, `unknown field `k`, expected one of `a`,
/// `b`` as `unknown key "k" (the keys are a, b)`, `duplicate field` as a key that appears
/// twice, and `f64` or `usize` as a number or a whole number.
fn in_words(why: &str) -> String {
    let quoted = |rest: &str| -> Option<(String, String)> {
        let (name, after) = rest.strip_prefix('`')?.split_once('`')?;
        Some((clip(name), after.to_string()))
    };
    if let Some((k, _)) = why.strip_prefix("missing field ").and_then(quoted) {
        return format!("the key \"{k}\" is missing");
    }
    if let Some((k, _)) = why.strip_prefix("duplicate field ").and_then(quoted) {
        return format!("the key \"{k}\" appears twice");
    }
    if let Some((k, after)) = why.strip_prefix("unknown field ").and_then(quoted) {
        let keys = after
            .trim_start_matches(", expected one of ")
            .trim_start_matches(", expected ")
            .replace("` or `", ", ")
            .replace('`', "");
        return format!("unknown key \"{k}\" (the keys are {keys})");
    }
    why.replace("expected f64", "expected a number")
        .replace("expected usize", "expected a whole number")
        .replace("expected u64", "expected a whole number")
}

/// A value as compact JSON text, numbers as `Num` writes them (a non-finite one as `null`).
pub fn write_json<T: Serialize + ?Sized>(value: &T) -> String {
    let mut out = Vec::with_capacity(256);
    let mut ser = serde_json::Serializer::with_formatter(&mut out, Numbers);
    // serde_json fails only on a map with keys that are not strings or on a type's own
    // error; the core's formats have neither, so `null` is never written for a whole value.
    match value.serialize(&mut ser) {
        Ok(()) => String::from_utf8(out).unwrap_or_else(|_| String::from("null")),
        Err(_) => String::from("null"),
    }
}

/// serde_json's compact output with numbers written by [`Num`]: the same text for a value as
/// the link format and every earlier file (`1`, not `1.0`; `0.000015`, not `1.5e-5`).
struct Numbers;

impl serde_json::ser::Formatter for Numbers {
    fn write_f64<W: ?Sized + std::io::Write>(&mut self, w: &mut W, x: f64) -> std::io::Result<()> {
        // serde_json writes a non-finite number as null before it gets here.
        write!(w, "{}", Num(x))
    }
}

/// A `T` read only from a JSON object: serde's derived structs also take an array of the
/// fields in order, which no pglab format is.
pub struct Object<T>(pub T);

impl<'de, T: serde::Deserialize<'de>> serde::Deserialize<'de> for Object<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Only<T>(std::marker::PhantomData<T>);
        impl<'de, T: serde::Deserialize<'de>> serde::de::Visitor<'de> for Only<T> {
            type Value = Object<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> std::result::Result<Object<T>, A::Error> {
                T::deserialize(serde::de::value::MapAccessDeserializer::new(map)).map(Object)
            }
        }
        d.deserialize_map(Only(std::marker::PhantomData))
    }
}

/// Nesting beyond [`MAX_DEPTH`], and numbers a finite f64 cannot hold as written.
fn scan(text: &str, what: &str) -> Result<()> {
    let b = text.as_bytes();
    let place = |i: usize| {
        let before = &b[..i.min(b.len())];
        let line = before.iter().filter(|&&c| c == b'\n').count() + 1;
        let col = before.iter().rev().take_while(|&&c| c != b'\n').count() + 1;
        format!("(line {line}, column {col})")
    };
    let mut depth = 0usize;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'[' | b'{' => {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Err(bad(what, format!("nested too deeply {}", place(i))));
                }
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            b'-' | b'0'..=b'9' => {
                let start = i;
                while i < b.len() && matches!(b[i], b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9')
                {
                    i += 1;
                }
                let token = &text[start..i];
                let mantissa = token.split(['e', 'E']).next().unwrap_or("");
                match token.parse::<f64>() {
                    Ok(x) if x == 0.0 && mantissa.bytes().any(|c| (b'1'..=b'9').contains(&c)) => {
                        return Err(bad(
                            what,
                            format!(
                                "the number {} too small to represent {}",
                                clip(token),
                                place(start)
                            ),
                        ))
                    }
                    Ok(x) if !x.is_finite() => {
                        return Err(bad(
                            what,
                            format!("a number too large to represent {}", place(start)),
                        ))
                    }
                    // A malformed number is serde_json's to name.
                    _ => {}
                }
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    Ok(())
}

/// A number as the link format and messages write it: shortest round trip, integers without
/// a fraction, the exponent form beyond 1e21 and below 1e-7.
pub(crate) struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // Rust's Display for f64 is the shortest text that parses back to the same bits and
        // never uses an exponent, so 1e300 would be 301 digits: use the exponent form there.
        let x = self.0;
        if x != 0.0 && (x.abs() >= 1e21 || x.abs() < 1e-7) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

/// A decimal number: `-?digits(.digits)?(e[+-]?digits)?`, finite.
pub(crate) fn parse_decimal(text: &str) -> Option<f64> {
    let b = text.as_bytes();
    let mut i = usize::from(b.first() == Some(&b'-'));
    let digits = |i: &mut usize| {
        let s = *i;
        while b.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i - s
    };
    if digits(&mut i) == 0 || text.len() > 40 {
        return None;
    }
    if b.get(i) == Some(&b'.') {
        i += 1;
        if digits(&mut i) == 0 {
            return None;
        }
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return None;
        }
    }
    if i != b.len() {
        return None;
    }
    text.parse::<f64>().ok().filter(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    fn read(text: &str) -> Result<Value> {
        read_json(text, "t")
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_a_signed_escape_refused() {
        assert_eq!(read("\u{feff}[1]").unwrap(), serde_json::json!([1]));
        assert!(read(r#""\u+123""#).is_err());
        assert_eq!(read(r#""\u0041""#).unwrap(), Value::String("A".into()));
    }

    #[test]
    fn an_underflowing_number_is_refused_as_written() {
        let e = read_json::<Value>(r#"{"alpha": 1e-400}"#, "the run description").unwrap_err();
        assert!(e.to_string().contains("1e-400 too small"), "{e}");
        for zero in ["0", "0.0", "-0e5", "0e-400"] {
            assert_eq!(read(zero).unwrap().as_f64(), Some(0.0), "{zero}");
        }
        // A string that looks like one is not a number.
        assert!(read(r#"["1e-400", "x\"1e999"]"#).is_ok());
    }

    #[test]
    fn numbers_round_trip_bit_for_bit() {
        for x in [
            0.1f64,
            1.0 / 3.0,
            5e-324,
            1.7976931348623157e308,
            -0.0,
            123456789.0,
            0.30000000000000004,
        ] {
            let back: f64 = read_json(&write_json(&x), "t").unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x}");
        }
        assert_eq!(write_json(&f64::NAN), "null");
        assert_eq!(
            write_json(&[1.0, -0.0, 1.5e-5, 1e300]),
            "[1,-0,0.000015,1e300]"
        );
    }

    #[test]
    fn malformed_text_is_refused() {
        for bad in [
            "",
            "[1,]",
            "01",
            "1.",
            "nul",
            "[1] x",
            "\"\\q\"",
            "1e999",
            "1e-400",
            "-2.5e-999",
            "{1:2}",
        ] {
            assert!(read(bad).is_err(), "{bad:?} must be refused");
        }
        let deep = "[".repeat(100) + &"]".repeat(100);
        let e = read(&deep).unwrap_err().to_string();
        assert!(e.contains("nested too deeply"), "{e}");
        // serde's words for keys are JSON's.
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct Two {
            rows: f64,
            cols: f64,
        }
        for (text, says) in [
            (
                r#"{"rows": 1}"#,
                r#"the key "cols" is missing (line 1, column 11)"#,
            ),
            (
                r#"{"rows": 1, "cols": 2, "x": 3}"#,
                r#"x: unknown key "x" (the keys are rows, cols)"#,
            ),
            (
                r#"{"rows": 1, "rows": 2}"#,
                r#"the key "rows" appears twice"#,
            ),
            (
                r#"{"rows": "a"}"#,
                r#"rows: invalid type: string "a", expected a number"#,
            ),
        ] {
            let e = read_json::<Two>(text, "t").unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        // A long value of the wrong type is not quoted whole.
        let huge = format!(r#"{{"rows": "{}"}}"#, "x".repeat(100_000));
        let e = read_json::<Two>(&huge, "t").unwrap_err().to_string();
        assert!(
            e.starts_with("cannot read t: rows: invalid type: string \"xxx"),
            "{e}"
        );
        assert!(e.len() < 400, "{} characters", e.len());
        let long = " ".repeat(MAX_JSON_BYTES + 1);
        assert!(read(&long).unwrap_err().to_string().contains("bytes"));
    }
}
