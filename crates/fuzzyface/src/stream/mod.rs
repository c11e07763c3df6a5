//! Streams: ESV JSON lines in, FMCV JSON lines out ([`pipe`], `fmcv
//! --jsonl`) or ARKit weights over OSC to an avatar app ([`osc`],
//! `stream`), or BML blocks from stdin played live ([`blocks`]). Both read their lines through [`lines`]; the common line of
//! `fmcv --jsonl` takes the allocation-free reader and writer of
//! [`jsonl`].

pub mod blocks;
pub mod jsonl;
pub mod lines;
pub mod osc;
pub mod pipe;
