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

    // A name that is not UTF-8 keeps its bytes.
    use std::os::unix::ffi::OsStrExt;
    let odd = |tail: &[u8]| dir.join(std::ffi::OsStr::from_bytes(&[b"caf\xe9_", tail].concat()));
    let status = Command::new(env!("CARGO_BIN_EXE_worley"))
        .args(["animate", "cells", "--frames", "2", "--size", "8x8", "--backend", "cpu", "-o"])
        .arg(odd(b"{frame}.png"))
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(png_rgb(&odd(b"0001.png")).0, 8);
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
    let exr = dir.join("x.exr");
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
        (&["render", "stone", "-o", s(&exr), "--depth", "16"], "--depth is for PNG files"),
        (&["bench", "--frames", "0"], "--frames"),
        (&["params", "glas"], "no material is called `glas`"),
    ];
    for (args, message) in cases {
        let err = fails(args);
        assert!(err.contains(message), "worley {args:?}: `{err}` lacks `{message}`");
        assert!(!out.exists() && !exr.exists(), "worley {args:?} left a file");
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
fn bench_reports_each_material_once_on_every_backend() {
    let table = ok(&[
        "bench",
        "--size",
        "8",
        "--frames",
        "1",
        "--material",
        "cells",
        "--material",
        "tiles",
        "--material",
        "cells",
    ]);
    let rows: Vec<&str> =
        table.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| material")).collect();
    assert_eq!(
        rows.iter().map(|r| r.split(" | ").next().unwrap()).collect::<Vec<_>>(),
        ["| cells", "| tiles"],
        "{table}"
    );
    // Every backend's frame rate is a positive number.
    for row in rows {
        let rates: Vec<f64> =
            row.trim_matches('|').split('|').skip(1).map(|c| c.trim().parse().unwrap()).collect();
        assert!(rates.len() >= 2 && rates.iter().all(|&r| r > 0.0), "{row}");
    }
}

#[test]
fn gallery_and_animations_check_everything_before_they_write() {
    let dir = scratch("whole");
    let gallery = dir.join("gallery");
    let err = fails(&["gallery", "-o", s(&gallery), "--size", "1", "--backend", "cpu"]);
    assert!(err.contains("at least 2"), "{err}");
    assert!(!gallery.exists(), "the gallery started");
    let tiny = ["--frames", "3", "--size", "8x8", "--backend", "cpu"];
    let animate = |pattern: &Path| {
        let mut args: Vec<String> = ["animate", "cells", "-o"].map(String::from).to_vec();
        args.push(s(pattern).to_string());
        args.extend(tiny.map(String::from));
        fails(&args.iter().map(String::as_str).collect::<Vec<_>>())
    };
    // A pattern whose frames would not be PNG files.
    let err = animate(&dir.join("f_{frame}.gif"));
    assert!(err.contains("numbered frames are PNG files"), "{err}");
    // A frame that cannot be written (its name is a folder): refused before the first is.
    std::fs::create_dir(dir.join("f_0001.png")).unwrap();
    let err = animate(&dir.join("f_{frame}.png"));
    assert!(err.contains("f_0001.png: it is a folder"), "{err}");
    assert!(!dir.join("f_0000.png").exists(), "a partial sequence");
    // A movie whose folder is missing: refused before rendering.
    let err = animate(&dir.join("none/a.png"));
    assert!(err.contains("does not exist"), "{err}");
    // A sequence that fails part-way (its third frame a link to a full device) leaves the
    // files there before as they were, and nothing of its own.
    if Path::new("/dev/full").exists() {
        let seq = dir.join("seq");
        std::fs::create_dir(&seq).unwrap();
        for i in [0, 1, 3] {
            std::fs::write(seq.join(format!("f_{i:04}.png")), b"old").unwrap();
        }
        std::os::unix::fs::symlink("/dev/full", seq.join("f_0002.png")).unwrap();
        let mut args = vec!["animate", "cells", "-o"];
        let pattern = seq.join("f_{frame}.png");
        args.push(s(&pattern));
        args.extend(["--frames", "4", "--size", "8x8", "--backend", "cpu"]);
        let err = fails(&args);
        assert!(err.contains("f_0002.png"), "{err}");
        let mut names: Vec<_> =
            std::fs::read_dir(&seq).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        names.sort();
        assert_eq!(names, ["f_0000.png", "f_0001.png", "f_0002.png", "f_0003.png"]);
        for i in [0, 1, 3] {
            assert_eq!(std::fs::read(seq.join(format!("f_{i:04}.png"))).unwrap(), b"old", "frame {i}");
        }
    }
    // A gallery one of whose files cannot be written: refused before any picture is made.
    std::fs::create_dir_all(gallery.join("index.html")).unwrap();
    let err = fails(&["gallery", "-o", s(&gallery), "--size", "8", "--backend", "cpu"]);
    assert!(err.contains("index.html: it is a folder"), "{err}");
    assert_eq!(std::fs::read_dir(&gallery).unwrap().count(), 1, "pictures were written");
    // Names whose folder is a file, or that end in `/`.
    std::fs::write(dir.join("file.txt"), b"").unwrap();
    for (path, message) in [("file.txt/x.png", "file.txt is not a folder"), ("x.png/", "names a folder")] {
        let path = dir.join(path);
        let err = fails(&["render", "cells", "-o", s(&path), "--size", "8x8", "--backend", "cpu"]);
        assert!(err.contains(message), "{err}");
    }
}

#[test]
fn outputs_go_through_links_devices_and_long_names() {
    let dir = scratch("outputs");
    let tiny = ["cells", "--size", "8x8", "--backend", "cpu"];
    let render = |path: &Path| {
        let mut args: Vec<String> = ["render"].into_iter().chain(tiny).map(String::from).collect();
        args.extend(["-o".to_string(), s(path).to_string()]);
        ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    };
    // A link is written where it points, and stays a link.
    let (target, link) = (dir.join("target.png"), dir.join("link.png"));
    std::fs::write(&target, b"old").unwrap();
    std::os::unix::fs::symlink(&target, &link).unwrap();
    render(&link);
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(png_rgb(&target).0, 8);
    // A name of 254 bytes, within the system's 255.
    let long = dir.join(format!("{}.png", "n".repeat(250)));
    render(&long);
    assert_eq!(png_rgb(&long).0, 8);
    let names: Vec<_> = std::fs::read_dir(&*dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(names.iter().all(|n| !n.to_string_lossy().ends_with(".part")), "{names:?}");
    // A device is written directly: the shader reaches standard output as with `-o -`.
    let via_device = ok(&["export", "cells", "-o", "/dev/stdout"]);
    assert_eq!(via_device, ok(&["export", "cells", "-o", "-"]));
    // `/dev/stdout` redirected to a file adds to it, as `>>` asks, rather than replacing it.
    let log = dir.join("log.wgsl");
    std::fs::write(&log, "// header\n").unwrap();
    let append = std::fs::OpenOptions::new().append(true).open(&log).unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_worley"))
        .args(["export", "cells", "-o", "/dev/stdout"])
        .stdout(append)
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(std::fs::read_to_string(&log).unwrap(), format!("// header\n{via_device}"));
    // A replaced file keeps its permissions.
    use std::os::unix::fs::PermissionsExt;
    let private = dir.join("private.png");
    std::fs::write(&private, b"old").unwrap();
    std::fs::set_permissions(&private, std::fs::Permissions::from_mode(0o600)).unwrap();
    render(&private);
    assert_eq!(std::fs::metadata(&private).unwrap().permissions().mode() & 0o777, 0o600);
    // An EXR file through a named pipe, which cannot seek, arrives whole.
    let (fifo, file) = (dir.join("pipe.exr"), dir.join("file.exr"));
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = std::thread::spawn({
        let fifo = fifo.clone();
        move || std::fs::read(fifo).unwrap()
    });
    render(&fifo);
    render(&file);
    assert_eq!(reader.join().unwrap(), std::fs::read(&file).unwrap());
    // Standard output that cannot take the text is an error, not a panic.
    if Path::new("/dev/full").exists() {
        for args in [&["list"][..], &["params", "stone"][..], &["export", "cells", "-o", "-"][..]] {
            let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
            let out = Command::new(env!("CARGO_BIN_EXE_worley")).args(args).stdout(full).output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "worley {args:?}: {err}");
            assert!(err.contains("cannot write to standard output") && !err.contains("panicked"), "{err}");
        }
    }
    // A reader that closed the pipe took what it wanted (`worley list 2>&1 | head -1`): no
    // error, and an error of the command's own still exits with 2 where standard error is that
    // closed pipe too, rather than panicking in the report.
    for (args, code) in [
        (&["list"][..], 0),
        (&["export", "cells", "-o", "-"][..], 0),
        (&["export", "cells", "-o", "/dev/stdout"][..], 0),
        (&["params", "nosuch"][..], 2),
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let status = Command::new(env!("CARGO_BIN_EXE_worley"))
            .args(args)
            .stdout(writer.try_clone().unwrap())
            .stderr(writer)
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(code), "worley {args:?} into a closed pipe");
    }
}

#[test]
fn stopped_by_a_signal_it_leaves_no_temporary_file() {
    let dir = scratch("stopped");
    let movie = dir.join("long.png");
    for signal in ["INT", "TERM"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_worley"))
            .args([
                "animate",
                "stone",
                "--frames",
                "10000",
                "--size",
                "256x256",
                "--backend",
                "cpu",
                "-q",
                "-o",
            ])
            .arg(&movie)
            .spawn()
            .unwrap();
        let part = || {
            std::fs::read_dir(&*dir)
                .unwrap()
                .any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".part"))
        };
        let start = std::time::Instant::now();
        while !part() {
            assert!(start.elapsed().as_secs() < 120, "no temporary file appeared");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let kill =
            Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap();
        assert!(kill.success());
        assert_eq!(child.wait().unwrap().code(), Some(130), "SIG{signal}");
        assert!(!part() && !movie.exists(), "SIG{signal} left a file");
    }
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
