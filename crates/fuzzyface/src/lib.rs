//! The fuzzyface application: the command line, the HTTP/WebSocket server,
//! figures, animation and the exports, on top of the library crates
//! (`model`, `fuzzy`, `expression`, `face`, `render`).

pub mod animate;
pub mod cli;
pub mod commands;
pub mod data;
pub mod draw;
pub mod figures;
pub mod output;
pub mod paper;
pub mod params;
pub mod server;
pub mod stdout;
pub mod study;
pub mod wire;
