//! A control for every parameter, made from its declaration: a slider for a number with a
//! short range (logarithmic when it spans decades), a drag field for a long one, a checkbox for
//! a toggle, a colour button for a colour. The parameter's name labels it and its doc is the
//! tooltip. A control only changes uniform values; it never touches a pipeline.

use eframe::egui;
use worley_shade::{Uniform, UniformKind, UniformValues};

/// Ranges wider than this get a drag field instead of a slider.
const SLIDER_SPAN: f32 = 1000.0;

/// Shows one control per uniform in `uniforms`, editing `values`; true when a value changed.
pub fn parameters(ui: &mut egui::Ui, uniforms: &[Uniform], values: &mut UniformValues) -> bool {
    let mut changed = false;
    for u in uniforms {
        changed |= control(ui, u, values);
    }
    changed
}

/// The control for `u`; true when its value changed.
fn control(ui: &mut egui::Ui, u: &Uniform, values: &mut UniformValues) -> bool {
    let Some(words) = values.get(&u.name).map(<[u32]>::to_vec) else { return false };
    let name = u.name.as_str();
    let response = match u.kind {
        UniformKind::Float { min, max, .. } => {
            let mut v = f32::from_bits(words[0]);
            let r = if max - min > SLIDER_SPAN {
                ui.horizontal(|ui| {
                    let r = ui.add(egui::DragValue::new(&mut v).range(min..=max).speed(0.01));
                    let label = ui.label(name);
                    r.labelled_by(label.id)
                })
                .inner
            } else {
                let log = min > 0.0 && max / min >= 100.0;
                ui.add(egui::Slider::new(&mut v, min..=max).logarithmic(log).text(name))
            };
            if r.changed() {
                set(values, name, |vs| vs.set_f32(name, &[v]));
            }
            r
        }
        UniformKind::Int { min, max, .. } => {
            let mut v = words[0];
            let r = if max - min > SLIDER_SPAN as u32 {
                ui.horizontal(|ui| {
                    let r = ui.add(egui::DragValue::new(&mut v).range(min..=max));
                    let label = ui.label(name);
                    r.labelled_by(label.id)
                })
                .inner
            } else {
                ui.add(egui::Slider::new(&mut v, min..=max).text(name))
            };
            if r.changed() {
                set(values, name, |vs| vs.set_u32(name, v));
            }
            r
        }
        UniformKind::Toggle { .. } => {
            let mut v = words[0] != 0;
            let r = ui.checkbox(&mut v, name);
            if r.changed() {
                set(values, name, |vs| vs.set_bool(name, v));
            }
            r
        }
        UniformKind::Color { .. } => {
            let mut rgb = [0, 1, 2].map(|i| f32::from_bits(words[i]));
            let r = ui
                .horizontal(|ui| {
                    let r = egui::widgets::color_picker::color_edit_button_rgb(ui, &mut rgb);
                    let label = ui.label(name);
                    r.labelled_by(label.id)
                })
                .inner;
            if r.changed() {
                set(values, name, |vs| vs.set_f32(name, &rgb));
            }
            r
        }
    };
    response.on_hover_text(&u.doc).changed()
}

/// Applies one edit; the value came from a control bounded by the declaration, so it fits.
fn set(
    values: &mut UniformValues,
    name: &str,
    edit: impl FnOnce(&mut UniformValues) -> Result<(), worley_shade::ShadeError>,
) {
    if let Err(e) = edit(values) {
        debug_assert!(false, "parameter `{name}` refused a value from its own control: {e}");
    }
}
