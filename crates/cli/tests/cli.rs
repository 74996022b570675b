//! The `worley` binary, run as a user runs it: every command, and every kind of bad input with
//! its message and exit code.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use worley_materials::{Preset, all, get, set};

/// A fresh scratch folder for one test, removed when the test passes and kept for a look when
/// it fails.
struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("worley-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

fn worley(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_worley")).args(args).output().expect("the binary runs")
}

fn ok(args: &[&str]) -> String {
    let out = worley(args);
    assert!(out.status.success(), "worley {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Runs a command that must fail with exit code 2 and returns its message.
fn fails(args: &[&str]) -> String {
    let out = worley(args);
    assert_eq!(out.status.code(), Some(2), "worley {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stderr).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn png_rgb(path: &Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path).unwrap().to_rgb8();
    (img.width(), img.height(), img.into_raw())
}

#[test]
fn list_and_params_describe_every_material() {
    let list = ok(&["list"]);
    for m in all() {
        assert!(list.contains(m.name()) && list.contains(m.doc()), "{list}");
        let params = ok(&["params", m.name()]);
        for u in m.program().uniforms() {
            assert!(params.contains(&u.name) && params.contains(&u.doc), "{}: {}", m.name(), u.name);
        }
    }
}

#[test]
fn render_writes_the_cpu_image_with_presets_and_sets_applied() {
    let dir = scratch("render");
    let preset = dir.join("p.toml");
    std::fs::write(&preset, "material = \"tiles\"\n[params]\nscale = 3.0\ncolor_1 = \"#ff00ff\"\n").unwrap();
    let out = dir.join("t.png");
    let args = ["render", "tiles", "-o", s(&out), "--size", "40x24", "--backend", "cpu", "--quiet"];
    let more = ["--preset", s(&preset), "--set", "mortar=0.2", "--preview", "sphere", "--seed", "9"];
    let cmd: Vec<&str> = args.iter().chain(&more).copied().collect();
    let out_run = worley(&cmd);
    assert!(out_run.status.success());
    assert!(
        out_run.stderr.is_empty(),
        "--quiet prints nothing: {}",
        String::from_utf8_lossy(&out_run.stderr)
    );
    let tiles = get("tiles").unwrap();
    let mut values =
        Preset::parse(&std::fs::read_to_string(&preset).unwrap()).unwrap().values(tiles).unwrap();
    for (k, v) in [("mortar", "0.2"), ("sphere", "true"), ("seed", "9")] {
        set(tiles, &mut values, k, v).unwrap();
    }
    let want = tiles.render(&values, 40, 24).unwrap().rgb8();
    assert_eq!(png_rgb(&out), (40, 24, want));

    let deep = dir.join("t16.png");
    ok(&["render", "stone", "-o", s(&deep), "--size", "16x16", "--depth", "16", "--backend", "cpu"]);
    assert!(matches!(image::open(&deep).unwrap(), image::DynamicImage::ImageRgb16(_)));

    let exr = dir.join("t.exr");
    ok(&["render", "stone", "-o", s(&exr), "--size", "16x8", "--backend", "cpu"]);
    let bytes = std::fs::read(&exr).unwrap();
    assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01], "EXR magic number");
    let text = String::from_utf8_lossy(&bytes);
    for channel in ["R", "G", "B", "f1", "f2", "height"] {
        assert!(text.contains(&format!("{channel}\0")), "channel {channel}");
    }
}

/// Without a valid `XDG_RUNTIME_DIR` (a headless machine's usual state), Mesa's Vulkan drivers,
/// where installed (lavapipe in CI), print an error on every start unless the binary sets it.
#[test]
fn a_headless_render_prints_nothing_with_quiet_and_no_valid_runtime_dir() {
    let dir = scratch("headless");
    let out = dir.join("c.png");
    let args = ["render", "cells", "-o", s(&out), "--size", "16x16", "--backend", "auto", "--quiet"];
    // Unset, and set to what libwayland calls invalid (not an absolute path).
    for runtime_dir in [None, Some("")] {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_worley"));
        match runtime_dir {
            None => cmd.env_remove("XDG_RUNTIME_DIR"),
            Some(d) => cmd.env("XDG_RUNTIME_DIR", d),
        };
        let run = cmd.args(args).output().expect("the binary runs");
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.is_empty(), "--quiet prints nothing with XDG_RUNTIME_DIR {runtime_dir:?}: {stderr}");
        assert_eq!(png_rgb(&out).0, 16);
    }
}

#[test]
fn animate_writes_looping_apng_gif_and_numbered_frames() {
    let dir = scratch("animate");
    let apng = dir.join("a.png");
    ok(&[
        "animate",
        "cells",
        "-o",
        s(&apng),
        "--frames",
        "4",
        "--fps",
        "12",
        "--size",
        "24x24",
        "--backend",
        "cpu",
    ]);
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&apng).unwrap()));
    let reader = decoder.read_info().unwrap();
    let actl = reader.info().animation_control.expect("an animated PNG");
    assert_eq!((actl.num_frames, actl.num_plays), (4, 0));

    let gif = dir.join("a.gif");
    ok(&["animate", "cells", "-o", s(&gif), "--frames", "3", "--size", "24x24", "--backend", "cpu"]);
    use image::AnimationDecoder;
    let frames =
        image::codecs::gif::GifDecoder::new(std::io::BufReader::new(std::fs::File::open(&gif).unwrap()))
            .unwrap()
            .into_frames()
            .collect_frames()
            .unwrap();
    assert_eq!(frames.len(), 3);

    let pattern = dir.join("f_{frame}.png");
    ok(&["animate", "cells", "-o", s(&pattern), "--frames", "3", "--size", "24x24", "--backend", "cpu"]);
    let (a, b) = (png_rgb(&dir.join("f_0000.png")), png_rgb(&dir.join("f_0001.png")));
    assert!(dir.join("f_0002.png").exists() && a != b, "frames exist and move");
}

/// Runs `tool args` when the tool is installed; fails when `WORLEY_REQUIRE_TOOLS=1` and it
/// is not.
fn external(tool: &str, args: &[&str]) {
    match Command::new(tool).args(args).output() {
        Ok(out) => assert!(out.status.success(), "{tool} {args:?}: {}", String::from_utf8_lossy(&out.stdout)),
        Err(_) if std::env::var("WORLEY_REQUIRE_TOOLS").as_deref() == Ok("1") => panic!("{tool} is required"),
        Err(_) => eprintln!("{tool} not installed: skipped"),
    }
}

#[test]
fn exported_shaders_pass_their_validators() {
    let dir = scratch("export");
    for m in ["stone", "stained_glass"] {
        for (lang, ext) in
            [("wgsl", "wgsl"), ("glsl", "comp"), ("hlsl", "hlsl"), ("msl", "metal"), ("spirv", "spv")]
        {
            let path = dir.join(format!("{m}.{ext}"));
            ok(&["export", m, "--lang", lang, "-o", s(&path)]);
            assert!(std::fs::metadata(&path).unwrap().len() > 1000, "{m} {lang}");
        }
        worley_shade::wgsl::validate(&std::fs::read_to_string(dir.join(format!("{m}.wgsl"))).unwrap())
            .unwrap();
        external("glslangValidator", &[s(&dir.join(format!("{m}.comp")))]);
        external("spirv-val", &[s(&dir.join(format!("{m}.spv")))]);
    }
    let stdout = ok(&["export", "tiles", "--lang", "wgsl", "-o", "-"]);
    assert!(stdout.contains("@compute"));
    assert!(fails(&["export", "tiles", "--lang", "spirv", "-o", "-"]).contains("binary"));
}

#[test]
fn gallery_writes_every_picture_a_sheet_and_an_index() {
    let dir = scratch("gallery");
    ok(&["gallery", "-o", s(&dir), "--size", "32", "--backend", "cpu", "--quiet"]);
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    for m in all() {
        for file in [format!("{}.png", m.name()), format!("{}_sphere.png", m.name())] {
            assert_eq!(png_rgb(&dir.join(&file)).0, 32, "{file}");
            assert!(html.contains(&format!("src=\"{file}\"")), "{file} in index.html");
        }
    }
    let (w, h, _) = png_rgb(&dir.join("gallery.png"));
    assert_eq!((w, h), (64, 16 * (all().len() as u32 * 2).div_ceil(4)));
}

#[test]
fn bad_input_is_a_clear_message_exit_code_2_and_no_file() {
    let dir = scratch("bad");
    let out = dir.join("x.png");
    let o = s(&out);
    let jpg = dir.join("x.jpg");
    let cases: &[(&[&str], &str)] = &[
        (&["render", "stoen", "-o", o], "did you mean `stone`"),
        (&["render", "stone", "-o", o, "--set", "mortr=0.1"], "did you mean `mortar`"),
        (&["render", "stone", "-o", o, "--set", "mortar=7"], "`mortar` must be from 0 to 1, not 7"),
        (&["render", "stone", "-o", o, "--set", "mortar"], "NAME=VALUE"),
        (&["render", "stone", "-o", o, "--size", "0x10"], "1 to 16384"),
        (&["render", "stone", "-o", o, "--size", "big"], "not a size"),
        (&["render", "stone", "-o", s(&jpg)], ".png or .exr"),
        (&["render", "stone", "-o", "/nonexistent/folder/x.png"], "does not exist"),
        (&["animate", "stone", "-o", o, "--fps", "0"], "--fps must be"),
        (&["params", "glas"], "no material is called `glas`"),
    ];
    for (args, message) in cases {
        let err = fails(args);
        assert!(err.contains(message), "worley {args:?}: `{err}` lacks `{message}`");
        assert!(!out.exists(), "worley {args:?} left a file");
    }
    let preset = dir.join("p.toml");
    std::fs::write(&preset, "material = \"stone\"\n[params]\nscale = = 2\n").unwrap();
    assert!(fails(&["render", "stone", "-o", o, "--preset", s(&preset)]).contains("line 3, column"));
    std::fs::write(&preset, "material = \"tiles\"\n").unwrap();
    assert!(fails(&["render", "stone", "-o", o, "--preset", s(&preset)]).contains("is for `tiles`"));
    assert!(
        fails(&["render", "stone", "-o", o, "--preset", s(&dir.join("none.toml"))]).contains("cannot read")
    );
    // A failed render over an existing file leaves it as it was, and no temporary file behind.
    std::fs::write(&out, b"old").unwrap();
    fails(&["render", "stone", "-o", o, "--set", "scale=0"]);
    assert_eq!(std::fs::read(&out).unwrap(), b"old");
    let names: Vec<_> = std::fs::read_dir(&*dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(names.iter().all(|n| !n.to_string_lossy().ends_with(".part")), "{names:?}");
}

#[test]
fn view_runs_the_viewer_or_says_how_to_get_it() {
    // Beside the binary (cargo builds the workspace's binaries into one folder).
    let beside = Path::new(env!("CARGO_BIN_EXE_worley")).with_file_name("worley-viewer");
    if beside.is_file() {
        let help = ok(&["view", "--", "--help"]);
        assert!(help.contains("--screenshot") && help.contains("--material"), "{help}");
    }
    // A `worley` alone, with no viewer beside it or on the PATH.
    let dir = scratch("view");
    let alone = dir.join("worley");
    std::fs::copy(env!("CARGO_BIN_EXE_worley"), &alone).unwrap();
    // Until every child forked meanwhile by another test's thread has exec'd, it holds the
    // copy's file open for writing, and running the copy fails with "Text file busy".
    let mut tries = 0;
    let out = loop {
        match Command::new(&alone).args(["view"]).env("PATH", "").output() {
            Err(e) if e.kind() == std::io::ErrorKind::ExecutableFileBusy && tries < 100 => {
                tries += 1;
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            run => break run.unwrap(),
        }
    };
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot start worley-viewer") && err.contains("cargo build --release -p worley-viewer"),
        "{err}"
    );
}
