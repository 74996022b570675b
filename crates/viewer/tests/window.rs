//! The real window under Xvfb: the viewer opens with each material, saves a screenshot of
//! itself, and the material's part of it matches the CPU render of the same values; on the
//! CPU path (asked for, or with no Vulkan driver at all) too.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// An X server on a free display, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts Xvfb, or says why not: `None` skips, unless `WORLEY_REQUIRE_TOOLS=1` (CI).
fn xvfb() -> Option<Xvfb> {
    let required = std::env::var("WORLEY_REQUIRE_TOOLS").as_deref() == Ok("1");
    for n in 0..20 {
        let number = 90 + (std::process::id() as usize + n) % 400;
        if Path::new(&format!("/tmp/.X11-unix/X{number}")).exists() {
            continue;
        }
        let spawned = Command::new("Xvfb")
            .args([
                format!(":{number}"),
                "-screen".into(),
                "0".into(),
                "1280x1024x24".into(),
                "-nolisten".into(),
                "tcp".into(),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn();
        let child = match spawned {
            Ok(c) => c,
            Err(e) => {
                assert!(
                    !required,
                    "WORLEY_REQUIRE_TOOLS=1 but Xvfb cannot start: {e} (apt-get install xvfb)"
                );
                eprintln!("skipping the window tests: Xvfb cannot start ({e}); apt-get install xvfb");
                return None;
            }
        };
        let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
        let deadline = Instant::now() + Duration::from_secs(10);
        let mut server = Xvfb { child, display: format!(":{number}") };
        while Instant::now() < deadline {
            if socket.exists() {
                return Some(server);
            }
            if let Ok(Some(_)) = server.child.try_wait() {
                break; // the display was taken after all: try the next
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = server.child.kill();
    }
    panic!("no free X display for Xvfb");
}

/// What a screenshot run printed.
struct Shot {
    image: image::RgbaImage,
    canvas: [u32; 4],
    backend: String,
    fps: f32,
}

fn screenshot(x: &Xvfb, dir: &Path, material: &str, extra: &[&str], env: &[(&str, &str)]) -> Shot {
    let file = dir.join(format!("{material}.png"));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_worley-viewer"));
    cmd.args(["--material", material, "--paused", "--size", "720x480", "--frames", "3", "--state"])
        .arg(dir.join("state.toml"))
        .arg("--screenshot")
        .arg(&file)
        .args(extra)
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().expect("the viewer runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{material}: {}\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let field = |key: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("no `{key}` in {stdout}"))
            .trim()
            .to_string()
    };
    let canvas: Vec<u32> = field("canvas ").split(' ').map(|v| v.parse::<f32>().unwrap() as u32).collect();
    Shot {
        image: image::open(&file).expect("a PNG screenshot").to_rgba8(),
        canvas: canvas.try_into().unwrap(),
        backend: field("backend "),
        fps: field("fps ").parse().unwrap(),
    }
}

/// The share of the canvas that differs from the CPU render of `material`'s defaults.
fn difference(shot: &Shot, material: &str) -> f64 {
    let m = worley_materials::get(material).unwrap();
    let [_, _, w, h] = shot.canvas;
    let reference = m.render(&m.defaults(), w, h).unwrap().rgb8();
    crate::mismatch_share(&crate::crop(&shot.image, shot.canvas), &reference, 6)
}

#[test]
fn the_window_shows_every_material_on_the_gpu_and_the_cpu() {
    let Some(x) = xvfb() else { return };
    let dir = crate::scratch("window");
    let gpu = worley_gpu::test_gpu().expect("a GPU adapter (WORLEY_REQUIRE_GPU=1)").is_some();
    if gpu {
        for m in worley_materials::all() {
            let shot = screenshot(&x, &dir, m.name(), &[], &[]);
            assert!(shot.backend.starts_with("GPU"), "{}", shot.backend);
            let share = difference(&shot, m.name());
            eprintln!(
                "{}: {:.3}% of the canvas differs ({}, {:.1} fps)",
                m.name(),
                share * 100.0,
                shot.backend,
                shot.fps
            );
            assert!(share < 0.01, "{}: {share}", m.name());
        }
    }
    // The CPU path: asked for, and forced by hiding every Vulkan driver.
    let cpu = screenshot(&x, &dir, "tiles", &["--cpu"], &[]);
    assert!(cpu.backend.starts_with("CPU") && cpu.backend.contains("--cpu"), "{}", cpu.backend);
    assert!(difference(&cpu, "tiles") < 0.001);
    let none = "/nonexistent/icd.json";
    let hidden =
        screenshot(&x, &dir, "borders", &[], &[("VK_DRIVER_FILES", none), ("VK_ICD_FILENAMES", none)]);
    assert!(hidden.backend.contains("no GPU adapter"), "{}", hidden.backend);
    assert!(difference(&hidden, "borders") < 0.001);
    assert!(!dir.join("state.toml").exists(), "a screenshot run leaves the state alone");
}

#[test]
fn bad_arguments_exit_2_with_a_message() {
    let dir = crate::scratch("window_args");
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_worley-viewer"))
            .args(args)
            .arg("--state")
            .arg(dir.join("state.toml"))
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let (code, err) = run(&["--material", "stoen"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("stone"), "suggests the closest name: {err}");
    let (code, err) = run(&["--material", "cells", "--set", "jitter=3"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("jitter") && err.contains("0 to 1"), "{err}");
    let (code, err) = run(&["--screenshot", "/nonexistent/dir/x.png"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("does not exist"), "{err}");
    let preset = dir.join("bad.toml");
    std::fs::write(&preset, "material = \"cells\"\nparams = 3\n").unwrap();
    let (code, err) = run(&["--preset", preset.to_str().unwrap()]);
    assert_eq!(code, Some(2));
    assert!(err.contains("line"), "{err}");
}
