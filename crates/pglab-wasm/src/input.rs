//! Reading JavaScript values without trusting them: the type is checked before anything is
//! copied, nothing is coerced (so no `valueOf`, `toString` or getter of the caller runs), and
//! strings are measured before they are copied into the module's memory.
//!
//! No JavaScript exception may unwind through a Rust frame: it would leave a handle's borrow
//! flag set and the module's stack pointer moved (a broken handle, then a broken module). So
//! every read that can run the caller's code (a Proxy trap, a getter, `Array.isArray` on a
//! revoked Proxy) goes through a catching import, and a throw becomes a clean error.

use pglab_core::error::clip;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

#[wasm_bindgen]
extern "C" {
    /// `Array.isArray(v)`, which throws on a revoked Proxy.
    #[wasm_bindgen(catch, js_namespace = Array, js_name = isArray)]
    fn is_array_or_throw(v: &JsValue) -> Result<bool, JsValue>;
    /// A Float64Array made here, never one of the caller's.
    #[wasm_bindgen(js_name = Float64Array)]
    type OwnFloat64Array;
    /// `new Float64Array(v)`: a copy made in JavaScript, which may run the caller's code (an
    /// iterator, a getter) or throw (a detached buffer, a Proxy).
    #[wasm_bindgen(catch, constructor, js_class = "Float64Array")]
    fn copy_of(v: &JsValue) -> Result<OwnFloat64Array, JsValue>;
}

/// Is `v` an array (a Proxy of one counts)? False where asking throws.
fn is_array(v: &JsValue) -> bool {
    is_array_or_throw(v).unwrap_or(false)
}

/// The error for a value whose reading threw.
fn unreadable(what: &str) -> JsError {
    JsError::new(&format!("{what} could not be read (reading it threw)"))
}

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
    if is_array(v) {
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

/// A string's length in UTF-16 units, read without copying it (None for a value that is not
/// a string).
pub fn string_length(v: &JsValue) -> Option<u32> {
    v.dyn_ref::<js_sys::JsString>()
        .map(js_sys::JsString::length)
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

/// A short list of short strings (undefined or null: empty). Its length and entries are read
/// with catching reads: an accessor or a Proxy trap may run (no handle is borrowed while a
/// free function reads its arguments), and may throw.
pub fn names(what: &str, v: &JsValue) -> Result<Vec<String>, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(Vec::new());
    }
    if !is_array(v) {
        return Err(wrong(what, "an array of strings", v));
    }
    let length = js_sys::Reflect::get(v, &JsValue::from_str("length"))
        .map_err(|_| unreadable(what))?
        .as_f64()
        .unwrap_or(f64::NAN);
    if !(0.0..=64.0).contains(&length) {
        return Err(JsError::new(&format!(
            "{what}: at most 64 entries are read"
        )));
    }
    (0..length as u32)
        .map(|i| {
            let entry = js_sys::Reflect::get_u32(v, i).map_err(|_| unreadable(what))?;
            text(what, &entry, 64)
        })
        .collect()
}

/// A Float64Array of at most `max` entries, copied: first in JavaScript (a catching call, so a
/// Proxy or a detached buffer is a clean error), then, its length checked, into the module.
pub fn float64s(what: &str, v: &JsValue, max: u32) -> Result<Vec<f64>, JsError> {
    // `instanceof` (the glue catches a throwing trap) and a real typed array (no Proxy).
    if v.dyn_ref::<js_sys::Float64Array>().is_none() || !js_sys::ArrayBuffer::is_view(v) {
        return Err(wrong(what, "a Float64Array", v));
    }
    let copy: js_sys::Float64Array = OwnFloat64Array::copy_of(v)
        .map_err(|_| unreadable(what))?
        .unchecked_into();
    if copy.length() > max {
        return Err(JsError::new(&format!(
            "{what} has {} entries; at most {max} are read",
            copy.length()
        )));
    }
    Ok(copy.to_vec())
}
