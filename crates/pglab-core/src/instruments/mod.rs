//! What the page and the command line show of a run beyond its step: the best return of the
//! policy class, the spread of an estimator and the seed band, exports, and sampled episodes.

pub mod class_best;
pub mod export;
pub mod spread;
pub mod trajectory;
