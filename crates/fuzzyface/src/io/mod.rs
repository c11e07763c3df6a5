//! Where output goes: standard output that a closed pipe does not break
//! ([`stdout`]), files written whole or not at all ([`atomic`]), and text
//! escaped for the SVG files ([`xml`]).

pub mod atomic;
pub mod stdout;
pub mod xml;

pub use atomic::{write_atomic, write_bytes, write_files};
