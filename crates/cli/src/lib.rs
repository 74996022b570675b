//! The `worley` command's shared pieces: its command line ([`args`]), where a render runs
//! ([`backend`]) and its file writers ([`output`]: PNG, EXR, animations, all written to a
//! temporary name and renamed), which the viewer uses too, so both render and save the same
//! way.

pub mod args;
pub mod backend;
pub mod output;
