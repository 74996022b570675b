//! Every material: its recorded program, its native render and the scalar reference agree;
//! its parameters are declared and checked; its picture matches the checked-in reference.

use std::path::PathBuf;

use worley_materials::{Image, Material, MaterialError, all, evaluate, get, glass_program, set, view_grid};
use worley_shade::{Column, Evaluator, UniformKind, UniformValues, wgsl};

/// Values of `m` with a few view parameters moved away from their defaults.
fn values(m: &dyn Material, settings: &[(&str, &str)]) -> UniformValues {
    let mut v = m.defaults();
    for (name, text) in settings {
        set(m, &mut v, name, text).unwrap();
    }
    v
}

/// Equal bits, NaNs of any payload counting as equal.
fn same_bits(a: &Image, b: &Image) -> bool {
    a.channels == b.channels
        && a.data.len() == b.data.len()
        && a.data.iter().zip(&b.data).all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
}

#[test]
fn native_render_is_the_recorded_program_and_the_scalar_code_bit_for_bit() {
    let (w, h) = (37, 23);
    for m in all() {
        for sphere in ["false", "true"] {
            let v = values(
                &**m,
                &[("sphere", sphere), ("time", "0.3"), ("zoom", "1.7"), ("center_x", "-2.5"), ("seed", "5")],
            );
            let native = m.render(&v, w, h).unwrap();
            let eval = evaluate(&**m, &v, w, h).unwrap();
            assert!(same_bits(&native, &eval), "{} (sphere {sphere}): native and eval differ", m.name());
            let grid = view_grid(w, h);
            let n = native.channels.len();
            for (x, y) in [(0, 0), (18, 11), (36, 22), (5, 17)] {
                let p = grid.point(x, y, 0);
                let scalar = m.sample(&v, [p[0], p[1]]).unwrap();
                let i = (y * w + x) as usize * n;
                assert_eq!(scalar, native.data[i..i + n], "{} at pixel ({x}, {y})", m.name());
            }
        }
    }
}

#[test]
fn programs_are_valid_wgsl_with_documented_parameters_in_range() {
    for m in all() {
        let shader = wgsl::compute(m.program(), "p", 2).unwrap();
        wgsl::validate(&shader.source).unwrap_or_else(|e| panic!("{}: {e}", m.name()));
        let names: Vec<&str> = m.program().uniforms().iter().map(|u| u.name.as_str()).collect();
        for shared in
            ["sphere", "zoom", "center_x", "light_azimuth", "time", "seed", "jitter", "motion", "scale"]
        {
            assert!(names.contains(&shared), "{} lacks `{shared}`", m.name());
        }
        for u in m.program().uniforms() {
            assert!(u.doc.len() > 10 && u.doc.ends_with('.'), "{}.{}: doc `{}`", m.name(), u.name, u.doc);
            let ok = match u.kind {
                UniformKind::Float { default, min, max } => min <= default && default <= max,
                UniformKind::Int { default, min, max } => min <= default && default <= max,
                UniformKind::Toggle { .. } => true,
                UniformKind::Color { default } => default.iter().all(|c| (0.0..=1.0).contains(c)),
            };
            assert!(ok, "{}.{}: default outside its range", m.name(), u.name);
        }
        assert!(!m.doc().is_empty() && m.channels()[..3] == ["r", "g", "b"]);
    }
}

#[test]
fn flat_fills_the_view_and_the_sphere_sits_on_black() {
    for m in all() {
        let flat = m.render(&m.defaults(), 32, 32).unwrap();
        let sphere = m.render(&values(&**m, &[("sphere", "true")]), 32, 32).unwrap();
        let n = flat.channels.len();
        let px = |img: &Image, x: usize, y: usize| -> f32 { img.data[(y * 32 + x) * n..][..3].iter().sum() };
        assert_eq!(px(&sphere, 0, 0), 0.0, "{}: corner outside the sphere", m.name());
        assert!(px(&sphere, 16, 16) > 0.01, "{}: centre of the sphere", m.name());
        assert!(px(&flat, 0, 0) > 0.0 || px(&flat, 31, 31) > 0.0, "{}: flat corners", m.name());
    }
}

#[test]
fn moving_points_change_the_picture_and_loop_after_one_unit_of_time() {
    for m in all() {
        let at = |t: &str| m.render(&values(&**m, &[("time", t)]), 48, 48).unwrap();
        let (a, b, c) = (at("0.1"), at("0.35"), at("1.1"));
        assert!(a.max_difference(&b) > 0.05, "{}: nothing moved", m.name());
        assert!(a.max_difference(&c) < 2e-3, "{}: no loop: {}", m.name(), a.max_difference(&c));
    }
}

#[test]
fn stained_glass_is_a_glass_shader_connected_to_a_cellular_program() {
    let glass = glass_program().unwrap();
    let inputs: Vec<&str> = glass.inputs().iter().map(|p| p.name.as_str()).collect();
    assert_eq!(inputs, ["tint", "opacity", "light"]);
    // Alone, clear glass passes `brightness` times the tinted light.
    let mut gv = UniformValues::defaults(&glass);
    gv.set_f32("glass_brightness", &[2.0]).unwrap();
    let cols = [0.5f32, 0.25, 1.0, 0.0, 1.0, 0.5, 1.0].map(|x| Column::from_f32(&[x]));
    let out = Evaluator::new(&glass).run(&cols, &gv).unwrap();
    let rgb: Vec<f32> = out.iter().map(|c| c.to_f32()[0]).collect();
    assert_eq!(rgb, [1.0, 0.25, 2.0]);

    let sg = get("stained_glass").unwrap();
    let names: Vec<&str> = sg.program().uniforms().iter().map(|u| u.name.as_str()).collect();
    assert!(names.contains(&"glass_brightness") && names.contains(&"lead"), "{names:?}");
    assert_eq!(sg.program().inputs().len(), 1, "only the screen position is left as an input");
    let base = sg.render(&sg.defaults(), 40, 40).unwrap();
    for (name, text) in [("glass_brightness", "0.5"), ("lead", "0.3"), ("color_1", "#00ff00")] {
        let moved = sg.render(&values(sg, &[(name, text)]), 40, 40).unwrap();
        assert!(base.max_difference(&moved) > 0.01, "`{name}` changes nothing");
    }
}

#[test]
fn bad_names_values_and_sizes_are_typed_errors() {
    assert!(get("stoen").err().unwrap().to_string().contains("did you mean `stone`"));
    let stone = get("stone").unwrap();
    let mut v = stone.defaults();
    let e = set(stone, &mut v, "mortr", "0.1").unwrap_err();
    assert!(matches!(&e, MaterialError::UnknownParam { suggestion: Some(s), .. } if s == "mortar"), "{e}");
    let e = set(stone, &mut v, "mortar", "7").unwrap_err();
    assert_eq!(e.to_string(), "`mortar` must be from 0 to 1, not 7");
    assert!(set(stone, &mut v, "mortar", "NaN").is_err());
    assert!(set(stone, &mut v, "seed", "-1").is_err());
    assert!(set(stone, &mut v, "sphere", "maybe").is_err());
    assert!(set(stone, &mut v, "color_mortar", "2,0,0").is_err());
    assert_eq!(v, stone.defaults(), "failed sets change nothing");
    assert_eq!(stone.render(&v, 0, 10).unwrap_err(), MaterialError::Size { width: 0, height: 10 });
    let other = get("tiles").unwrap().defaults();
    assert!(matches!(stone.render(&other, 8, 8), Err(MaterialError::Values { .. })));
}

/// Each material at 64x64, flat, at time 0.25, equals `tests/golden/NAME.png` exactly. On a
/// mismatch the candidate is written beside it as `NAME.new.png`; `WORLEY_BLESS=1` rewrites.
#[test]
fn golden_images() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let bless = std::env::var_os("WORLEY_BLESS").is_some();
    let mut failed = Vec::new();
    for m in all() {
        let img = m.render(&values(&**m, &[("time", "0.25")]), 64, 64).unwrap();
        let path = dir.join(format!("{}.png", m.name()));
        if bless {
            std::fs::create_dir_all(&dir).unwrap();
            img.save_png(&path).unwrap();
            continue;
        }
        let want = image::open(&path).map(|i| i.to_rgb8().into_raw());
        if want.as_ref().ok() != Some(&img.rgb8()) {
            let candidate = dir.join(format!("{}.new.png", m.name()));
            img.save_png(&candidate).unwrap();
            failed.push(candidate.display().to_string());
        }
    }
    assert!(failed.is_empty(), "renders differ from the references; candidates: {failed:?}");
}
