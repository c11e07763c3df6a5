//! One module per command: its flags (clap) and a thin handler that
//! parses them through [`crate::params`] and calls one product.

pub mod animate;
pub mod bml;
pub mod dataset;
pub mod demo;
pub mod emotions;
pub mod examples;
pub mod explain;
pub mod export;
pub mod figures;
pub mod fll;
pub mod fmcv;
pub mod render;
pub mod rules;
pub mod serve;
pub mod stream;
pub mod study;
pub mod style;
