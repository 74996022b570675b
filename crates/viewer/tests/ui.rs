//! The viewer's UI driven in-process by egui_kittest, drawing on the GPU (lavapipe in CI):
//! a slider moves a uniform and the picture, without a new pipeline; the window shows the
//! material as the CPU renders it; the picker and the file actions work.

use eframe::{egui, egui_wgpu};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use egui_kittest::wgpu::WgpuTestRenderer;
use worley_materials::Preset;
use worley_viewer::{Options, Outcome, Start, Viewer, wgpu_setup};

/// A harness showing `material`, paused, with a fresh state in `dir`; `None` (skip) without a
/// GPU unless `WORLEY_REQUIRE_GPU=1`.
fn harness(
    material: &str,
    dir: &std::path::Path,
    edit: impl FnOnce(&mut Start),
) -> Option<Harness<'static, Viewer>> {
    let gpu = worley_gpu::test_gpu().expect("a GPU adapter (WORLEY_REQUIRE_GPU=1)")?;
    let options = Options {
        material: Some(material.into()),
        paused: true,
        state: Some(dir.join("state.toml")),
        ..Options::default()
    };
    let mut start = options.start().expect("a valid start");
    edit(&mut start);
    // One renderer for the harness's pictures and the viewer's canvas texture, on `gpu`.
    let config = egui_wgpu::WgpuConfiguration { wgpu_setup: wgpu_setup(&gpu), ..Default::default() };
    let instance = gpu.handles().0;
    let options = egui_wgpu::RendererOptions::PREDICTABLE;
    let render = worley_gpu::block_on(egui_wgpu::RenderState::create(&config, &instance, None, options))
        .expect("a render state on the test GPU");
    let viewer = Viewer::new(Some(&render), Ok(gpu), start, Outcome::default());
    let mut h = Harness::builder()
        .with_size(egui::vec2(900.0, 640.0))
        .renderer(WgpuTestRenderer::from_render_state(render))
        .build_ui_state(|ui, viewer: &mut Viewer| viewer.show(ui), viewer);
    h.run();
    Some(h)
}

/// Scrolls button `label` into view and clicks it.
fn click(h: &mut Harness<'_, Viewer>, label: &str) {
    h.get_by_role_and_label(Role::Button, label).scroll_to_me();
    h.run();
    h.get_by_role_and_label(Role::Button, label).click();
    h.run();
}

fn zoom(h: &Harness<'_, Viewer>) -> f32 {
    f32::from_bits(h.state().values().get("zoom").unwrap()[0])
}

#[test]
fn dragging_a_slider_redraws_without_a_new_pipeline() {
    let dir = crate::scratch("ui_slider");
    let Some(mut h) = harness("cells", &dir, |_| {}) else { return };
    assert!(h.state().display().on_gpu());
    let before = h.state().display().read().unwrap();
    let pipelines = h.state().display().pipelines_created().unwrap();
    let zoom_before = zoom(&h);

    let slider = h.get_by_role_and_label(Role::Slider, "zoom").rect();
    let (from, to) = (slider.center(), slider.center() + egui::vec2(slider.width() * 0.3, 0.0));
    h.hover_at(from);
    h.drag_at(from);
    h.hover_at(to);
    h.drop_at(to);
    h.run();

    let zoom_after = zoom(&h);
    assert!(zoom_after > zoom_before * 1.05, "zoom went from {zoom_before} to {zoom_after}");
    let after = h.state().display().read().unwrap();
    assert_eq!(before.len(), after.len());
    let changed = before.iter().zip(&after).filter(|(a, b)| a != b).count();
    assert!(changed > before.len() / 4, "only {changed} of {} texel components changed", before.len());
    assert_eq!(h.state().display().pipelines_created().unwrap(), pipelines, "a slider built a pipeline");
}

#[test]
fn the_window_shows_what_the_cpu_renders() {
    let dir = crate::scratch("ui_window");
    for name in ["stone", "stained_glass"] {
        let Some(mut h) = harness(name, &dir, |_| {}) else { return };
        let image = h.render().expect("a rendered window");
        let r = h.state().canvas_rect().expect("the canvas was drawn");
        let rect = [r.min.x as u32, r.min.y as u32, r.width() as u32, r.height() as u32];
        let shown = crate::crop(&image, rect);
        let material = h.state().material();
        let reference = material.render(h.state().values(), rect[2], rect[3]).unwrap().rgb8();
        let share = crate::mismatch_share(&shown, &reference, 6);
        eprintln!(
            "{name}: {:.4}% of {}x{} pixels differ by more than 6 levels",
            share * 100.0,
            rect[2],
            rect[3]
        );
        assert!(share < 0.01, "{name}: {share}");
    }
}

#[test]
fn the_picker_switches_material_and_remembers_values() {
    let dir = crate::scratch("ui_picker");
    let Some(mut h) = harness("cells", &dir, |_| {}) else { return };
    h.get_by_role_and_label(Role::ComboBox, "material").click();
    h.run();
    h.get_by_label("tiles").click();
    h.run();
    assert_eq!(h.state().material().name(), "tiles");
    assert!(h.query_by_role_and_label(Role::Slider, "mortar").is_some(), "tiles' own controls are shown");
    let state = h.state().state();
    assert_eq!(state.material, "tiles");
    let pipelines = h.state().display().pipelines_created().unwrap();
    assert!(pipelines >= 3, "cells, tiles and the canvas copy: {pipelines}");
}

#[test]
fn file_actions_save_images_presets_and_shaders() {
    let dir = crate::scratch("ui_files");
    let (image, preset, shader) = (dir.join("shot.png"), dir.join("look.toml"), dir.join("look.wgsl"));
    let paths = (image.clone(), preset.clone(), shader.clone());
    let Some(mut h) = harness("hammered", &dir, move |s| {
        s.state.image_path = paths.0.display().to_string();
        s.state.image_size = [96, 64];
        s.state.preset_path = paths.1.display().to_string();
        s.state.shader_path = paths.2.display().to_string();
        worley_materials::set(s.material, &mut s.values, "depth", "1.25").unwrap();
    }) else {
        return;
    };
    for (button, file) in [("Save image", &image), ("Save preset", &preset), ("Save WGSL", &shader)] {
        click(&mut h, button);
        let status = h.state().status().cloned().expect("a message");
        let name = file.display().to_string();
        assert!(!status.1 && status.0.starts_with(&format!("saved {name}")), "{button}: {status:?}");
    }
    let png = image::open(&image).unwrap();
    assert_eq!((png.width(), png.height()), (96, 64));
    let saved = Preset::parse(&std::fs::read_to_string(&preset).unwrap()).unwrap();
    assert_eq!(saved.material, "hammered");
    assert_eq!(saved.params.get("depth").and_then(toml::Value::as_float), Some(1.25));
    let wgsl = std::fs::read_to_string(&shader).unwrap();
    assert!(wgsl.contains("@compute"), "a compute shader");

    // Change the depth, then load the preset back.
    h.state_mut().set("depth", "0.5").unwrap();
    assert_eq!(h.state().values().get("depth").unwrap(), &[0.5f32.to_bits()]);
    click(&mut h, "Load preset");
    assert_eq!(h.state().values().get("depth").unwrap(), &[1.25f32.to_bits()]);

    // A bad path is a message, not a crash.
    std::fs::write(&preset, "material = \"nope\"").unwrap();
    click(&mut h, "Load preset");
    let status = h.state().status().cloned().unwrap();
    assert!(status.1 && status.0.contains("nope"), "{status:?}");
}

fn float(h: &Harness<'_, Viewer>, name: &str) -> f32 {
    f32::from_bits(h.state().values().get(name).unwrap()[0])
}

#[test]
fn dragging_pans_and_scrolling_zooms_the_picture() {
    let dir = crate::scratch("ui_pan");
    let Some(mut h) = harness("borders", &dir, |_| {}) else { return };
    let canvas = h.state().canvas_rect().unwrap(); // pixels, and the harness has one pixel per point
    let (x0, y0, z0) = (float(&h, "center_x"), float(&h, "center_y"), zoom(&h));
    let from = canvas.center();
    h.hover_at(from);
    h.drag_at(from);
    h.hover_at(from + egui::vec2(-100.0, 50.0));
    h.drop_at(from + egui::vec2(-100.0, 50.0));
    h.run();
    // 100 pixels left moves the view right by 100 pixels' worth of texture: 2 * zoom / height each.
    let per_pixel = 2.0 * z0 / canvas.height();
    assert!((float(&h, "center_x") - (x0 + 100.0 * per_pixel)).abs() < 1e-3, "{}", float(&h, "center_x"));
    assert!((float(&h, "center_y") - (y0 + 50.0 * per_pixel)).abs() < 1e-3, "{}", float(&h, "center_y"));
    h.hover_at(from);
    h.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, 200.0),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
        modifiers: egui::Modifiers::NONE,
    });
    h.run();
    assert!(zoom(&h) < z0 * 0.9, "scrolling up zooms in: {} from {z0}", zoom(&h));
}

#[test]
fn the_state_saved_holds_the_values_shown() {
    let dir = crate::scratch("ui_state");
    let Some(mut h) = harness("organic", &dir, |_| {}) else { return };
    h.state_mut().set("offset", "0.75").unwrap();
    h.state().save_state();
    let saved = worley_viewer::ViewerState::load(&dir.join("state.toml")).unwrap();
    assert_eq!(saved.material, "organic");
    assert!(!saved.playing, "started paused");
    let organic = worley_materials::get("organic").unwrap();
    assert_eq!(saved.values(organic).get("offset").unwrap(), &[0.75f32.to_bits()]);
}
