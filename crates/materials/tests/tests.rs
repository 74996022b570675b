//! Integration tests of worley-materials.

mod materials;
mod pieces;
