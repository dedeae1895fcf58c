//! The view models' JSON trees: the one builder the snapshot's parts (`view`) and the
//! instruments' (`instruments`) share, below both.

use pglab_core::json::Value as J;

/// A JSON object from (key, value) pairs.
pub(crate) fn obj(fields: Vec<(&str, J)>) -> J {
    J::Object(
        fields
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
    )
}
