//! Test support: the packed recordings of the reference and networks built from them.
#![allow(dead_code)]

pub mod golden;
pub mod nets;
