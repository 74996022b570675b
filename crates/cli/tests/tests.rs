//! Integration tests of the worley binary and of its file writers.
mod cli;
mod output;
