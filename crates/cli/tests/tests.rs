//! Integration tests of the worley binary.
mod cli;
