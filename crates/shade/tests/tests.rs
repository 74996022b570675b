//! Integration tests of worley-shade: one case table through every executor, the shader
//! algebra's laws, and snapshots of the generated IR text and WGSL.

mod algebra;
mod cases;
mod common;
mod export;
mod snapshots;
