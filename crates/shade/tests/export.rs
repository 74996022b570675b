//! Exported GLSL and SPIR-V are checked by the reference validators (Debian's `glslang-tools`
//! and `spirv-tools`). Without them the test says so and passes, unless
//! `WORLEY_REQUIRE_TOOLS=1` (as in CI), where a missing tool fails it.

use std::process::Command;

use worley_shade::{Lang, ShaderCode, export, wgsl};

use crate::cases::{self, Case};

fn tool(name: &str) -> Option<&str> {
    let found = Command::new(name).arg("--version").output().is_ok();
    if !found && std::env::var("WORLEY_REQUIRE_TOOLS").as_deref() == Ok("1") {
        panic!("{name} is required (WORLEY_REQUIRE_TOOLS=1) but not installed");
    }
    if !found {
        eprintln!("skipping the {name} check: install glslang-tools and spirv-tools to run it");
    }
    found.then_some(name)
}

fn check<C: Case>(dir: &std::path::Path) {
    let p = cases::record::<C>();
    let shader = wgsl::compute(&p, "p", 3).expect("compute");
    if let Some(glslang) = tool("glslangValidator") {
        let ShaderCode::Text(glsl) = export::export(&shader, Lang::Glsl).expect("glsl") else {
            panic!("text")
        };
        let f = dir.join(format!("{}.comp", C::NAME));
        std::fs::write(&f, glsl).expect("write");
        let out = Command::new(glslang).arg(&f).output().expect("runs");
        assert!(out.status.success(), "{}: {}", C::NAME, String::from_utf8_lossy(&out.stdout));
    }
    if let Some(val) = tool("spirv-val") {
        let code = export::export(&shader, Lang::SpirV).expect("spirv");
        let f = dir.join(format!("{}.spv", C::NAME));
        std::fs::write(&f, code.to_bytes()).expect("write");
        let out = Command::new(val).arg(&f).output().expect("runs");
        assert!(out.status.success(), "{}: {}", C::NAME, String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn glsl_and_spirv_pass_the_reference_validators() {
    let dir = std::env::temp_dir().join(format!("worley-shade-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("mkdir");
    check::<cases::Arithmetic>(&dir);
    check::<cases::Integer>(&dir);
    check::<cases::Transcendental>(&dir);
    check::<cases::Lazy>(&dir);
    check::<cases::SortingNetwork>(&dir);
    std::fs::remove_dir_all(&dir).ok();
}
