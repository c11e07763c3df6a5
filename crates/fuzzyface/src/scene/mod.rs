//! The face as pictures: camera presets and a reusable face renderer
//! ([`draw`]), and a timeline's frames ([`frames`]).

pub mod draw;
pub mod frames;
