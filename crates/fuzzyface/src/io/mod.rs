//! Where output goes and how lines come in: standard output that a closed
//! pipe does not break ([`stdout`]), files written whole or not at all
//! ([`atomic`]), text escaped for the SVG files ([`xml`]), input lines
//! of bounded length ([`lines`]) and files read with a cap ([`read`]).

pub mod atomic;
pub mod lines;
pub mod read;
pub mod stdout;
pub mod xml;

pub use atomic::{write_atomic, write_bytes, write_files};
