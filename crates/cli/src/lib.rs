//! The `worley` command's shared pieces: its command line ([`args`]) and its file writers
//! ([`output`]: PNG, EXR, animations, all written to a temporary name and renamed), which the
//! viewer uses too, so both save the same files the same way.

pub mod args;
pub mod output;
