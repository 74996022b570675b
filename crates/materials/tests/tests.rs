//! Integration tests of worley-materials.
mod materials;
