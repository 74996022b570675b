//! Integration tests of worley-cellular.

mod executors;
mod oracle;
mod properties;
