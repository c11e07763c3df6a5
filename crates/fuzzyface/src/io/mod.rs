//! Where output goes: standard output that a closed pipe does not break
//! ([`stdout`]), and files written whole or not at all ([`atomic`]).

pub mod atomic;
pub mod stdout;

pub use atomic::{write_atomic, write_bytes, write_files};
