//! Snapshots of generated text under `tests/out/`: the IR dump and the WGSL compute shader of
//! every case. A changed snapshot fails the test; run with `WORLEY_BLESS=1` to accept the new
//! text, and review the diff. CI also fails when a snapshot is missing from the checkout.

use std::path::PathBuf;

use worley_shade::{Program, RecF32, Vec3, wgsl};

use crate::cases::{self, Case};

fn check(path: &str, text: &str) {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/out").join(path);
    let bless = std::env::var_os("WORLEY_BLESS").is_some();
    match std::fs::read_to_string(&file) {
        Ok(old) if old == text => {}
        Ok(_) if !bless => {
            let new = file.with_extension("new");
            std::fs::write(&new, text).expect("write candidate");
            panic!(
                "snapshot {} changed; the new text is in {} (WORLEY_BLESS=1 accepts it)",
                file.display(),
                new.display()
            );
        }
        _ => {
            std::fs::create_dir_all(file.parent().expect("parent")).expect("mkdir");
            std::fs::write(&file, text).expect("write snapshot");
        }
    }
}

fn snapshot<C: Case>() {
    let p = cases::record::<C>();
    check(&format!("ir/{}.txt", C::NAME), &p.to_string());
    check(&format!("wgsl/{}.wgsl", C::NAME), &wgsl::compute(&p, "p", 1).expect("compute").source);
}

#[test]
fn ir_and_wgsl_snapshots() {
    snapshot::<cases::Arithmetic>();
    snapshot::<cases::CompareSelect>();
    snapshot::<cases::Elementary>();
    snapshot::<cases::Transcendental>();
    snapshot::<cases::Integer>();
    snapshot::<cases::LongTuples>();
    snapshot::<cases::SortingNetwork>();
    snapshot::<cases::Lazy>();
}

#[test]
fn error_message_snapshots() {
    let a = Program::record("a", |r| {
        let x: RecF32 = r.input("x");
        r.output("y", x * 2.0);
    })
    .unwrap();
    let b = Program::record("b", |r| {
        let p: Vec3<RecF32> = r.input("p");
        r.output("z", p.x());
    })
    .unwrap();
    let messages = [
        a.connect(&b).unwrap_err().to_string(),
        a.combine(&a.rename_output("y", "w").unwrap()).unwrap().connect(&a).unwrap_err().to_string(),
        a.connect_by_name(&b).unwrap_err().to_string(),
        a.bind_f32("q", &[1.0]).unwrap_err().to_string(),
        a.bind_f32("x", &[1.0, 2.0]).unwrap_err().to_string(),
        a.freeze("speed", None).unwrap_err().to_string(),
        a.rename_output("y", "fn").unwrap_err().to_string(),
        a.combine(&a).unwrap_err().to_string(),
        wgsl::compute(&a.combine(&b).unwrap(), "x", 1).unwrap_err().to_string(),
    ];
    check("errors.txt", &(messages.join("\n") + "\n"));
}
