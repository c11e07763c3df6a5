//! The fuzzyface application: the command line and its products, on top
//! of the library crates (`model`, `fuzzy`, `expression`, `face`,
//! `render`).
//!
//! The layout (see `docs/src/architecture.md`), from the top down:
//!
//! - [`cli`] and [`commands`]: the clap tree; each command parses its
//!   flags through [`params`] and calls one product.
//! - Products: [`viewer`] (the live page and its HTTP + WebSocket API),
//!   [`study`] (the recognition study), [`export`] (glTF, OBJ, avatar
//!   retargeting), [`stream`] (JSON lines in, FMCV lines or OSC out),
//!   [`media`] (the figures, PNG, GIF and APNG), [`plot`] (membership
//!   function plots) and [`fll`] (any fuzzylite engine).
//! - Shared layers: [`http`] (listen-and-serve, guards, API errors),
//!   [`params`] (every user value, parsed once), [`wire`] (every JSON
//!   shape that leaves the program), [`scene`] (camera presets, the face
//!   renderer, a timeline's frames), [`io`] (stdout and atomic files),
//!   [`paper`] and [`data`] (the paper's examples, the example files).

pub mod cli;
pub mod commands;
pub mod data;
pub mod dataset;
pub mod export;
pub mod fll;
pub mod http;
pub mod io;
pub mod media;
pub mod paper;
pub mod params;
pub mod plot;
pub mod scene;
pub mod stream;
pub mod study;
pub mod viewer;
pub mod wire;
