//! Integration tests of pglab-core: each quantity checked against an independent method.
#![allow(clippy::unwrap_used, missing_docs)]

mod util;

mod tests {
    mod actor_critic;
    mod class_best;
    mod codec;
    mod cooperative;
    mod curve;
    mod estimators;
    mod exact;
    mod fixtures;
    mod instruments;
    mod layers;
    mod learners;
    mod links;
    mod properties;
    mod recommended;
    mod simulation;
    mod sparse;
    mod spread;
    mod theorems;
    mod timeline;
    mod worlds;
}
