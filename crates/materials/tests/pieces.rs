//! The small pieces: gradients by the chain rule, ramps and palettes, sRGB, name suggestions,
//! colour parsing, presets.

use worley_materials::color::{pick, ramp, srgb8, srgb16};
use worley_materials::dual::Dual;
use worley_materials::{Preset, PresetError, closest, get, set_words};
use worley_shade::Tuple;

/// `f(x, y) = smoothstep(0.2, 0.8, x * y + x^2)` against central differences.
#[test]
fn chain_rule_matches_finite_differences() {
    let f = |x: f64, y: f64| {
        let v = x * y + x * x;
        let t = ((v - 0.2) / 0.6).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    };
    for &(x, y) in &[(0.3f32, 0.7f32), (0.5, 0.4), (0.2, 0.9)] {
        let dx = Dual { value: x, grad: Tuple([1.0, 0.0]) };
        let dy = Dual { value: y, grad: Tuple([0.0, 1.0]) };
        let d = (dx * dy + dx.square()).smoothstep(0.2, 0.8);
        let h = 1e-4;
        let gx = (f(x as f64 + h, y as f64) - f(x as f64 - h, y as f64)) / (2.0 * h);
        let gy = (f(x as f64, y as f64 + h) - f(x as f64, y as f64 - h)) / (2.0 * h);
        assert!((d.value as f64 - f(x as f64, y as f64)).abs() < 1e-6);
        assert!((d.grad.0[0] as f64 - gx).abs() < 1e-3, "d/dx at {x},{y}: {} vs {gx}", d.grad.0[0]);
        assert!((d.grad.0[1] as f64 - gy).abs() < 1e-3, "d/dy at {x},{y}: {} vs {gy}", d.grad.0[1]);
    }
}

#[test]
fn ramp_hits_its_stops_and_blends_between() {
    let stops = [Tuple([0.0f32, 0.0, 0.0]), Tuple([1.0, 0.0, 0.0]), Tuple([1.0, 1.0, 1.0])];
    assert_eq!(ramp(0.0, stops).0, [0.0, 0.0, 0.0]);
    assert_eq!(ramp(0.5, stops).0, [1.0, 0.0, 0.0]);
    assert_eq!(ramp(1.0, stops).0, [1.0, 1.0, 1.0]);
    assert_eq!(ramp(0.75, stops).0, [1.0, 0.5, 0.5]);
    assert_eq!(ramp(-3.0, stops).0, [0.0, 0.0, 0.0]);
}

#[test]
fn pick_splits_the_unit_interval_evenly() {
    let pal = [Tuple([0.0f32; 3]), Tuple([1.0; 3]), Tuple([2.0; 3]), Tuple([3.0; 3])];
    for (t, want) in [(0.0, 0.0), (0.24, 0.0), (0.25, 1.0), (0.6, 2.0), (0.99, 3.0)] {
        assert_eq!(pick(t, pal).0[0], want, "t = {t}");
    }
}

#[test]
fn srgb_encoding_is_the_standard_curve() {
    assert_eq!(srgb8(0.0), 0);
    assert_eq!(srgb8(1.0), 255);
    assert_eq!(srgb8(0.215_861), 128); // sRGB 128/255 is linear 0.2159
    assert_eq!(srgb8(f32::NAN), 0);
    assert_eq!(srgb16(2.0), 65535);
}

#[test]
fn colours_parse_as_linear_triples_or_srgb_hex() {
    let stone = get("stone").unwrap();
    let color = |text: &str| {
        set_words(stone, "color_mortar", text)
            .ok()
            .map(|w| w.iter().map(|&x| f32::from_bits(x)).collect::<Vec<_>>())
    };
    assert_eq!(color("0.5, 0, 1"), Some(vec![0.5, 0.0, 1.0]));
    assert_eq!(color("#ffffff"), Some(vec![1.0, 1.0, 1.0]));
    let grey = color("#808080").unwrap();
    assert!((grey[0] - 0.2158).abs() < 1e-3, "{grey:?}");
    assert_eq!(color("#fff"), None);
    assert_eq!(color("1,2,3"), None);
    assert_eq!(color("red"), None);
}

#[test]
fn presets_round_trip_and_report_where_they_are_wrong() {
    let stone = get("stone").unwrap();
    let text = "material = \"stone\"\n[params]\nscale = 6\nsphere = true\ncolor_mortar = [0.1, 0.2, 0.3]\nseed = 3\n";
    let p = Preset::parse(text).unwrap();
    let v = p.values(stone).unwrap();
    assert_eq!(v.get("scale").unwrap(), [6.0f32.to_bits()]);
    assert_eq!(v.get("sphere").unwrap(), [u32::MAX], "true is all ones, as in WGSL masks");
    let back = Preset::parse(&Preset::capture(stone, &v).to_toml()).unwrap();
    assert_eq!(back.values(stone).unwrap(), v);

    let e = Preset::parse("material = \"stone\"\n[params]\nscale = = 6\n").unwrap_err();
    assert!(e.to_string().contains("line 3"), "{e}");
    let e = Preset::parse("material = \"stone\"\n[params]\nscale = 99\n").unwrap().values(stone).unwrap_err();
    assert_eq!(e.to_string(), "`scale` must be from 0.25 to 64, not 99");
    let e = Preset::parse("material = \"stone\"\n[params]\nscale = { a = 1 }\n").unwrap().values(stone);
    assert!(matches!(e, Err(PresetError::Kind { .. })));
    assert!(Preset::parse("material = \"stone\"\ncolour = 1\n").is_err(), "unknown keys are refused");
}

#[test]
fn typos_get_a_suggestion_and_nonsense_does_not() {
    let names = ["stone", "stained_glass", "tiles", "hammered"];
    assert_eq!(closest("stoen", names).as_deref(), Some("stone"));
    assert_eq!(closest("staind_glass", names).as_deref(), Some("stained_glass"));
    assert_eq!(closest("tile", names).as_deref(), Some("tiles"));
    assert_eq!(closest("xyzzyq", names), None);
}
