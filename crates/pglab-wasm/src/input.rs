//! Reading JavaScript values without trusting them: the type is checked before anything is
//! copied, nothing is coerced (so no `valueOf`, `toString` or getter of the caller runs), and
//! strings are measured before they are copied into the module's memory.

use pglab_core::json::clip;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// What a value is, for messages (never its whole text).
pub fn describe(v: &JsValue) -> String {
    if let Some(s) = v.dyn_ref::<js_sys::JsString>() {
        if s.length() > 60 {
            return format!("a string of {} characters", s.length());
        }
        return format!("\"{}\"", clip(&String::from(s)));
    }
    if let Some(x) = v.as_f64() {
        return x.to_string();
    }
    if let Some(b) = v.as_bool() {
        return b.to_string();
    }
    if v.is_null() {
        return "null".into();
    }
    if v.is_undefined() {
        return "nothing".into();
    }
    if v.is_symbol() {
        return "a symbol".into();
    }
    if v.is_bigint() {
        return "a BigInt".into();
    }
    if js_sys::Array::is_array(v) {
        return "an array".into();
    }
    if v.is_function() {
        return "a function".into();
    }
    "an object".into()
}

/// The error for a value of the wrong kind.
pub fn wrong(what: &str, expected: &str, got: &JsValue) -> JsError {
    JsError::new(&format!("{what} must be {expected}, got {}", describe(got)))
}

/// A string of at most `max` UTF-16 units.
pub fn text(what: &str, v: &JsValue, max: u32) -> Result<String, JsError> {
    let s = v
        .dyn_ref::<js_sys::JsString>()
        .ok_or_else(|| wrong(what, "a string", v))?;
    if s.length() > max {
        return Err(JsError::new(&format!(
            "{what} is {} characters long; at most {max} are read",
            s.length()
        )));
    }
    Ok(String::from(s))
}

/// A number (a JavaScript number, not a string or an object that converts to one).
pub fn number(what: &str, v: &JsValue) -> Result<f64, JsError> {
    v.as_f64().ok_or_else(|| wrong(what, "a number", v))
}

/// A whole number in `[lo, hi]`.
pub fn whole(what: &str, v: &JsValue, lo: f64, hi: f64) -> Result<u64, JsError> {
    let x = number(what, v)?;
    if x.is_finite() && x.fract() == 0.0 && (lo..=hi).contains(&x) {
        Ok(x as u64)
    } else {
        Err(JsError::new(&format!(
            "{what} must be a whole number from {lo} to {hi}, got {x}"
        )))
    }
}

/// A short list of short strings (undefined or null: empty).
pub fn names(what: &str, v: &JsValue) -> Result<Vec<String>, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(Vec::new());
    }
    if !js_sys::Array::is_array(v) {
        return Err(wrong(what, "an array of strings", v));
    }
    let list: &js_sys::Array = v.unchecked_ref();
    if list.length() > 64 {
        return Err(JsError::new(&format!(
            "{what}: at most 64 entries are read"
        )));
    }
    // Reading an element can run the caller's code (an accessor index, a Proxy): harmless
    // here, since no handle is borrowed while a free function reads its arguments.
    (0..list.length())
        .map(|i| text(what, &list.get(i), 64))
        .collect()
}
