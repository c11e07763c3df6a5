//! The face as pictures: the built face kept between runs ([`cache`]),
//! camera presets and a reusable face renderer ([`draw`]), and a
//! timeline's frames ([`frames`]).

pub mod cache;
pub mod draw;
pub mod frames;
