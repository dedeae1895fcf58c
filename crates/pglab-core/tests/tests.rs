//! Integration tests of pglab-core: each quantity checked against an independent method.
#![allow(clippy::unwrap_used, missing_docs)]

mod util;

mod tests {
    mod codec;
    mod cooperative;
    mod estimators;
    mod exact;
    mod instruments;
    mod properties;
    mod simulation;
    mod sparse;
    mod theorems;
}
