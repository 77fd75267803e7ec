//! Shared test support: the proptest strategies every invariant test reuses.
#![allow(dead_code)]

pub mod invariants;
pub mod strategies;
