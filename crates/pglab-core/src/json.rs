//! A small JSON reader and writer for world files and run descriptions.
//!
//! Why not serde_json: the core is also the browser's module, and these two shapes are read
//! once per link; a hand-written reader keeps the wasm small, bounds what hostile text can
//! cost (length and nesting are limited before anything is built) and lets every error name
//! the field. Numbers are read by `str::parse::<f64>` (correctly rounded) and written by
//! Rust's shortest round-trip formatting, so a value survives the trip bit for bit.

use std::fmt::Write as _;

use crate::error::{Error, Result};

/// Longest JSON text accepted (a 100 x 100 world with every cell listed fits easily).
pub const MAX_JSON_BYTES: usize = 4 << 20;
/// Deepest nesting accepted.
pub const MAX_DEPTH: usize = 32;

/// A parsed JSON value. Objects keep their keys in order (duplicates are refused).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `null`.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// A number (always finite).
    Number(f64),
    /// A string.
    String(String),
    /// An array.
    Array(Vec<Value>),
    /// An object, keys in the order written.
    Object(Vec<(String, Value)>),
}

impl Value {
    /// What kind of value this is, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Null => "null",
            Value::Bool(_) => "a boolean",
            Value::Number(_) => "a number",
            Value::String(_) => "a string",
            Value::Array(_) => "an array",
            Value::Object(_) => "an object",
        }
    }

    /// The member `key` of an object.
    pub fn get(&self, key: &str) -> Option<&Value> {
        match self {
            Value::Object(m) => m.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }
}

fn bad(what: &str, why: impl Into<String>) -> Error {
    Error::Parse {
        what: what.to_string(),
        why: why.into(),
    }
}

/// Parse one JSON document; `what` names it in errors (e.g. "world file").
pub fn parse(text: &str, what: &str) -> Result<Value> {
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
    let mut p = Parser {
        s: text.as_bytes(),
        i: 0,
        what,
    };
    p.ws();
    let v = p.value(0)?;
    p.ws();
    if p.i != p.s.len() {
        return Err(p.err("unexpected text after the end of the JSON value"));
    }
    Ok(v)
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    what: &'a str,
}

impl Parser<'_> {
    fn err(&self, why: &str) -> Error {
        // Line and column of the position, for a person looking at the file.
        let before = &self.s[..self.i.min(self.s.len())];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let col = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        bad(self.what, format!("{why} (line {line}, column {col})"))
    }

    fn ws(&mut self) {
        while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.s.get(self.i) {
            self.i += 1;
        }
    }

    fn eat(&mut self, lit: &[u8]) -> bool {
        if self.s[self.i..].starts_with(lit) {
            self.i += lit.len();
            true
        } else {
            false
        }
    }

    fn value(&mut self, depth: usize) -> Result<Value> {
        if depth > MAX_DEPTH {
            return Err(self.err("nested too deeply"));
        }
        match self.s.get(self.i) {
            None => Err(self.err("the text ends where a value was expected")),
            Some(b'{') => self.object(depth),
            Some(b'[') => self.array(depth),
            Some(b'"') => self.string().map(Value::String),
            Some(b't') if self.eat(b"true") => Ok(Value::Bool(true)),
            Some(b'f') if self.eat(b"false") => Ok(Value::Bool(false)),
            Some(b'n') if self.eat(b"null") => Ok(Value::Null),
            Some(b'-' | b'0'..=b'9') => self.number(),
            Some(_) => Err(self.err("expected a value")),
        }
    }

    fn object(&mut self, depth: usize) -> Result<Value> {
        self.i += 1;
        let mut members: Vec<(String, Value)> = Vec::new();
        self.ws();
        if self.eat(b"}") {
            return Ok(Value::Object(members));
        }
        loop {
            self.ws();
            if self.s.get(self.i) != Some(&b'"') {
                return Err(self.err("expected a quoted key"));
            }
            let key = self.string()?;
            if members.iter().any(|(k, _)| *k == key) {
                return Err(self.err(&format!("the key \"{}\" appears twice", clip(&key))));
            }
            self.ws();
            if !self.eat(b":") {
                return Err(self.err("expected ':' after a key"));
            }
            self.ws();
            let v = self.value(depth + 1)?;
            members.push((key, v));
            self.ws();
            if self.eat(b",") {
                continue;
            }
            if self.eat(b"}") {
                return Ok(Value::Object(members));
            }
            return Err(self.err("expected ',' or '}'"));
        }
    }

    fn array(&mut self, depth: usize) -> Result<Value> {
        self.i += 1;
        let mut items = Vec::new();
        self.ws();
        if self.eat(b"]") {
            return Ok(Value::Array(items));
        }
        loop {
            self.ws();
            items.push(self.value(depth + 1)?);
            self.ws();
            if self.eat(b",") {
                continue;
            }
            if self.eat(b"]") {
                return Ok(Value::Array(items));
            }
            return Err(self.err("expected ',' or ']'"));
        }
    }

    fn string(&mut self) -> Result<String> {
        self.i += 1; // the opening quote
        let mut out = String::new();
        loop {
            let start = self.i;
            while let Some(&b) = self.s.get(self.i) {
                if b == b'"' || b == b'\\' || b < 0x20 {
                    break;
                }
                self.i += 1;
            }
            // The input is a &str and we stopped at ASCII, so this slice is valid UTF-8.
            out.push_str(std::str::from_utf8(&self.s[start..self.i]).unwrap_or_default());
            match self.s.get(self.i) {
                None => return Err(self.err("a string is not closed")),
                Some(b'"') => {
                    self.i += 1;
                    return Ok(out);
                }
                Some(b'\\') => {
                    self.i += 1;
                    let c = match self.s.get(self.i) {
                        Some(b'"') => '"',
                        Some(b'\\') => '\\',
                        Some(b'/') => '/',
                        Some(b'b') => '\u{8}',
                        Some(b'f') => '\u{c}',
                        Some(b'n') => '\n',
                        Some(b'r') => '\r',
                        Some(b't') => '\t',
                        Some(b'u') => {
                            let hex = self
                                .s
                                .get(self.i + 1..self.i + 5)
                                // Four hex digits, no sign (from_str_radix takes "+123").
                                .filter(|h| h.iter().all(u8::is_ascii_hexdigit))
                                .and_then(|h| std::str::from_utf8(h).ok())
                                .and_then(|h| u32::from_str_radix(h, 16).ok())
                                .ok_or_else(|| self.err("a \\u escape needs four hex digits"))?;
                            self.i += 4;
                            // Lone surrogates (and pairs, which no field of ours needs) become U+FFFD.
                            char::from_u32(hex).unwrap_or('\u{fffd}')
                        }
                        _ => return Err(self.err("an unknown escape in a string")),
                    };
                    self.i += 1;
                    out.push(c);
                }
                Some(_) => return Err(self.err("a control character inside a string")),
            }
        }
    }

    fn number(&mut self) -> Result<Value> {
        let start = self.i;
        self.eat(b"-");
        let digits = |p: &mut Self| {
            let s = p.i;
            while let Some(b'0'..=b'9') = p.s.get(p.i) {
                p.i += 1;
            }
            p.i - s
        };
        let int = self.i;
        if digits(self) == 0 || (self.s[int] == b'0' && self.i - int > 1) {
            return Err(self.err("a malformed number"));
        }
        if self.eat(b".") && digits(self) == 0 {
            return Err(self.err("a malformed number"));
        }
        if matches!(self.s.get(self.i), Some(b'e' | b'E')) {
            self.i += 1;
            if matches!(self.s.get(self.i), Some(b'+' | b'-')) {
                self.i += 1;
            }
            if digits(self) == 0 {
                return Err(self.err("a malformed number"));
            }
        }
        let text = std::str::from_utf8(&self.s[start..self.i]).unwrap_or_default();
        // A literal with a nonzero digit before its exponent that reads as 0 underflowed
        // (1e-400): refused, or it would be taken, and reported, as 0.
        let mantissa = text.split(['e', 'E']).next().unwrap_or_default();
        let nonzero = mantissa.bytes().any(|b| matches!(b, b'1'..=b'9'));
        match text.parse::<f64>() {
            Ok(x) if x == 0.0 && nonzero => Err(self.err(&format!(
                "{} too small to represent (it would be 0)",
                clip(text)
            ))),
            Ok(x) if x.is_finite() => Ok(Value::Number(x)),
            _ => Err(self.err("a number too large to represent")),
        }
    }
}

/// Clip a quoted value for a message ([`crate::error::clip`]).
pub use crate::error::clip;

/// Write a value as compact JSON (a non-finite number as `null`).
pub fn write(v: &Value) -> String {
    let mut out = String::new();
    write_into(v, &mut out);
    out
}

fn write_into(v: &Value, out: &mut String) {
    match v {
        Value::Null => out.push_str("null"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        // JSON has no NaN or infinity: they are written as null (the core never sends one).
        Value::Number(x) if !x.is_finite() => out.push_str("null"),
        Value::Number(x) => {
            let _ = write!(out, "{}", Num(*x));
        }
        Value::String(s) => write_string(s, out),
        Value::Array(items) => {
            out.push('[');
            for (i, x) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_into(x, out);
            }
            out.push(']');
        }
        Value::Object(members) => {
            out.push('{');
            for (i, (k, x)) in members.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_string(k, out);
                out.push(':');
                write_into(x, out);
            }
            out.push('}');
        }
    }
}

fn write_string(s: &str, out: &mut String) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// A number as JSON writes it: shortest round trip, integers without a fraction.
pub struct Num(pub f64);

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
pub fn parse_decimal(text: &str) -> Option<f64> {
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

    #[test]
    fn a_byte_order_mark_is_skipped_and_a_signed_escape_refused() {
        assert_eq!(
            parse("\u{feff}[1]", "x").unwrap(),
            Value::Array(vec![Value::Number(1.0)])
        );
        assert!(parse(r#""\u+123""#, "x").is_err());
        assert_eq!(
            parse(r#""\u0041""#, "x").unwrap(),
            Value::String("A".into())
        );
    }

    #[test]
    fn an_underflowing_number_is_refused_as_written() {
        let e = parse(r#"{"alpha": 1e-400}"#, "the run description").unwrap_err();
        assert!(e.to_string().contains("1e-400 too small"), "{e}");
        for zero in ["0", "0.0", "-0e5", "0e-400"] {
            assert_eq!(parse(zero, "t").unwrap(), Value::Number(0.0), "{zero}");
        }
    }

    #[test]
    fn round_trips_and_refuses() {
        let text = r#"{"a":[1,-2.5,1e-300,true,null,"x\"\n\u00e9"],"b":{}}"#;
        let v = parse(text, "t").unwrap();
        assert_eq!(parse(&write(&v), "t").unwrap(), v);
        for x in [
            0.1,
            1.0 / 3.0,
            5e-324,
            1.7976931348623157e308,
            -0.0,
            123456789.0,
        ] {
            let back = parse(&write(&Value::Number(x)), "t").unwrap();
            assert_eq!(back, Value::Number(x));
        }
        for bad in [
            "",
            "[1,]",
            "{\"a\":1,\"a\":2}",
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
            assert!(parse(bad, "t").is_err(), "{bad:?} must be refused");
        }
        let deep = "[".repeat(100) + &"]".repeat(100);
        assert!(parse(&deep, "t").is_err());
    }
}
