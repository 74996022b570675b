//! The viewer window: a material picker and the animation on top, a control for every
//! parameter and the file actions on the left, the material in the middle (drag to pan, scroll
//! to zoom), and a status line.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use eframe::egui;
use worley_cli::output::{self, Still};
use worley_gpu::Gpu;
use worley_materials::{Material, Preset};
use worley_shade::{UniformKind, UniformValues, export, wgsl};

use crate::controls;
use crate::display::Display;
use crate::options::Start;
use crate::state::ViewerState;

/// How the run ended, for `main`'s exit code: an error message, if any.
pub type Outcome = Arc<Mutex<Option<String>>>;

/// The viewer: the material shown, its values, and the backend drawing it.
pub struct Viewer {
    material: &'static dyn Material,
    values: UniformValues,
    state: ViewerState,
    state_path: Option<PathBuf>,
    display: Display,
    clock: FrameClock,
    status: Option<(String, bool)>,
    screenshot: Option<Screenshot>,
    canvas: Option<egui::Rect>,
    outcome: Outcome,
}

/// A pending screenshot of the whole window.
struct Screenshot {
    path: PathBuf,
    frames_left: u32,
    requested: bool,
    image: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
}

impl Viewer {
    /// A viewer for `start`, drawing on `gpu` when it is there and the window's renderer is
    /// wgpu on its device (`render`; else on the CPU, saying why); `outcome` receives an error
    /// that should fail the run.
    #[must_use]
    pub fn new(
        render: Option<&eframe::egui_wgpu::RenderState>,
        gpu: Result<Gpu, String>,
        start: Start,
        outcome: Outcome,
    ) -> Viewer {
        let display = match (gpu, render) {
            (Ok(gpu), Some(render)) => Display::gpu(gpu, render),
            (Ok(_), None) => Display::cpu("the window has no wgpu renderer"),
            (Err(why), _) => Display::cpu(why),
        };
        Viewer {
            material: start.material,
            values: start.values,
            state: start.state,
            state_path: start.state_path,
            display,
            clock: FrameClock::default(),
            status: None,
            screenshot: start.screenshot.map(|(path, frames)| Screenshot {
                path,
                frames_left: frames,
                requested: false,
                image: Arc::default(),
            }),
            canvas: None,
            outcome,
        }
    }

    /// The material shown.
    #[must_use]
    pub fn material(&self) -> &'static dyn Material {
        self.material
    }

    /// The values it is drawn with.
    #[must_use]
    pub fn values(&self) -> &UniformValues {
        &self.values
    }

    /// Sets parameter `name` from text, as `--set` does.
    pub fn set(&mut self, name: &str, text: &str) -> Result<(), worley_materials::MaterialError> {
        worley_materials::set(self.material, &mut self.values, name, text)
    }

    /// The backend that draws.
    #[must_use]
    pub fn display(&self) -> &Display {
        &self.display
    }

    /// The state as it would be saved now.
    #[must_use]
    pub fn state(&self) -> ViewerState {
        let mut state = self.state.clone();
        state.remember(self.material, &self.values);
        state
    }

    /// Where the material was last drawn in the window, in physical pixels.
    #[must_use]
    pub fn canvas_rect(&self) -> Option<egui::Rect> {
        self.canvas
    }

    /// The last action's message and whether it was an error.
    #[must_use]
    pub fn status(&self) -> Option<&(String, bool)> {
        self.status.as_ref()
    }

    /// Shows the whole window.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        self.clock.tick();
        if self.state.playing {
            self.advance(ui.input(|i| i.stable_dt).min(0.1));
            ui.ctx().request_repaint();
        }
        egui::Panel::top("top").show(ui, |ui| self.top_bar(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_line(ui));
        egui::Panel::left("parameters").resizable(true).default_size(300.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
        });
        egui::CentralPanel::no_frame().show(ui, |ui| self.central(ui));
        self.screenshot_step(ui.ctx());
    }

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let mut chosen = self.material.name();
            egui::ComboBox::from_label("material").selected_text(chosen).show_ui(ui, |ui| {
                for m in worley_materials::all() {
                    ui.selectable_value(&mut chosen, m.name(), m.name()).on_hover_text(m.doc());
                }
            });
            if chosen != self.material.name() {
                self.switch(chosen);
            }
            let label = if self.state.playing { "Pause" } else { "Play" };
            if ui.button(label).on_hover_text("Run or stop time (the feature points' motion).").clicked() {
                self.state.playing = !self.state.playing;
            }
            ui.add(egui::Slider::new(&mut self.state.speed, 0.0..=2.0).text("speed"))
                .on_hover_text("Loops of the animation per second.");
            ui.separator();
            ui.label(format!("{:.1} fps", self.clock.fps()));
            ui.separator();
            let backend = self.display.describe();
            if self.display.on_gpu() {
                ui.label(backend);
            } else {
                ui.colored_label(egui::Color32::from_rgb(255, 170, 60), backend);
            }
        });
    }

    fn status_line(&mut self, ui: &mut egui::Ui) {
        match &self.status {
            Some((text, true)) => ui.colored_label(egui::Color32::from_rgb(255, 90, 90), text),
            Some((text, false)) => ui.label(text),
            None => ui.label(self.material.doc()),
        };
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading(self.material.name());
        let uniforms = self.material.program().uniforms();
        controls::parameters(ui, uniforms, &mut self.values);
        if ui.button("Defaults").on_hover_text("Every parameter back to its default.").clicked() {
            let time = self.float("time");
            self.values = self.material.defaults();
            if let Some(t) = time {
                self.set_float("time", t);
            }
        }
        ui.separator();
        ui.heading("Files");
        self.files(ui);
    }

    fn files(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            for (i, name) in ["width", "height"].into_iter().enumerate() {
                let label = ui.label(name);
                let side =
                    egui::DragValue::new(&mut self.state.image_size[i]).range(1..=worley_materials::MAX_SIDE);
                ui.add(side).labelled_by(label.id).on_hover_text("Pixels of the saved image.");
            }
        });
        path_field(ui, "image file", &mut self.state.image_path, "A .png or .exr file.");
        self.action(ui, "Save image", "Render offscreen at the size above and save.", Self::save_image);
        ui.add_space(6.0);
        path_field(ui, "preset file", &mut self.state.preset_path, "A preset (TOML).");
        ui.horizontal(|ui| {
            self.action(
                ui,
                "Save preset",
                "Save the parameters that differ from the defaults.",
                Self::save_preset,
            );
            self.action(
                ui,
                "Load preset",
                "Load the material and parameters of a preset.",
                Self::load_preset,
            );
        });
        ui.add_space(6.0);
        path_field(ui, "shader file", &mut self.state.shader_path, "Where to save the WGSL.");
        let ctx = ui.ctx().clone();
        ui.horizontal(|ui| {
            self.action(ui, "Save WGSL", "Save the material as a WGSL compute shader.", |v| {
                let code = v.wgsl()?;
                let path = PathBuf::from(&v.state.shader_path);
                output::atomic(&path, |f| Ok(f.write_all(code.as_bytes())?))?;
                Ok(format!("saved {}", path.display()))
            });
            self.action(ui, "Copy WGSL", "Copy the WGSL compute shader to the clipboard.", |v| {
                let code = v.wgsl()?;
                let n = code.len();
                ctx.copy_text(code);
                Ok(format!("copied the WGSL ({n} bytes) to the clipboard"))
            });
        });
    }

    /// A button that runs `act` and shows its message in the status line.
    fn action(
        &mut self,
        ui: &mut egui::Ui,
        label: &str,
        hint: &str,
        act: impl FnOnce(&mut Self) -> anyhow::Result<String>,
    ) {
        if ui.button(label).on_hover_text(hint).clicked() {
            let result = act(self);
            self.status = Some(match result {
                Ok(message) => (message, false),
                Err(e) => (format!("{e:#}"), true),
            });
        }
    }

    fn central(&mut self, ui: &mut egui::Ui) {
        let ppp = ui.ctx().pixels_per_point();
        // Whole pixels, so each texel of the canvas lands on one pixel of the window.
        let avail = ui.available_rect_before_wrap();
        let snap = |p: egui::Pos2| egui::pos2((p.x * ppp).round() / ppp, (p.y * ppp).round() / ppp);
        let rect = egui::Rect::from_min_max(snap(avail.min), snap(avail.max));
        let pixels =
            [((rect.width() * ppp).round() as u32).max(1), ((rect.height() * ppp).round() as u32).max(1)];
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        if response.dragged() {
            let d = response.drag_delta() * ppp;
            self.pan(d.x, d.y, pixels[1]);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.zoom_by((-scroll * 0.002).exp());
            }
        }
        match self.display.update(ui.ctx(), self.material, &self.values, pixels) {
            Ok(texture) => {
                let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                ui.painter().image(texture, rect, uv, egui::Color32::WHITE);
                self.canvas =
                    Some(egui::Rect::from_min_size((rect.min.to_vec2() * ppp).to_pos2(), rect.size() * ppp));
            }
            Err(e) => {
                ui.painter().text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    format!("cannot draw {}: {e:#}", self.material.name()),
                    egui::FontId::proportional(16.0),
                    egui::Color32::from_rgb(255, 90, 90),
                );
            }
        }
    }

    /// Moves time on by `dt` seconds; time wraps at a whole number of loops, so the motion
    /// stays continuous.
    fn advance(&mut self, dt: f32) {
        if let Some(t) = self.float("time") {
            let t = (t + dt * self.state.speed).rem_euclid(1000.0);
            self.set_float("time", t);
        }
    }

    /// Pans by a drag of `dx`, `dy` pixels on a canvas `height` pixels high.
    fn pan(&mut self, dx: f32, dy: f32, height: u32) {
        let (Some(x), Some(y), Some(zoom)) =
            (self.float("center_x"), self.float("center_y"), self.float("zoom"))
        else {
            return;
        };
        let per_pixel = 2.0 * zoom / height as f32;
        self.set_float("center_x", x - dx * per_pixel);
        self.set_float("center_y", y + dy * per_pixel);
    }

    /// Zooms the view by `factor` (above 1 shows more of the texture).
    fn zoom_by(&mut self, factor: f32) {
        if let Some(z) = self.float("zoom") {
            self.set_float("zoom", z * factor);
        }
    }

    fn float(&self, name: &str) -> Option<f32> {
        self.values.get(name).map(|w| f32::from_bits(w[0]))
    }

    /// Sets a float parameter, clamped to its declared range.
    fn set_float(&mut self, name: &str, v: f32) {
        let range =
            self.material.program().uniforms().iter().find(|u| u.name == name).and_then(|u| match u.kind {
                UniformKind::Float { min, max, .. } => Some((min, max)),
                _ => None,
            });
        if let Some((min, max)) = range {
            let _ = self.values.set_f32(name, &[v.clamp(min, max)]);
        }
    }

    /// Shows material `name`, with the values it had when last shown.
    fn switch(&mut self, name: &str) {
        let Ok(next) = worley_materials::get(name) else { return };
        self.state.remember(self.material, &self.values);
        let time = self.float("time");
        self.material = next;
        self.values = self.state.values(next);
        if let Some(t) = time {
            self.set_float("time", t);
        }
        self.state.material = next.name().into();
        self.status = None;
    }

    fn save_image(&mut self) -> anyhow::Result<String> {
        let path = PathBuf::from(&self.state.image_path);
        let kind = output::still_kind(&path)?;
        output::check_writable(&path)?;
        let [w, h] = self.state.image_size;
        let image = self.display.render(self.material, &self.values, w, h)?;
        output::atomic(&path, |f| match kind {
            Still::Png => output::png(f, &image, 8),
            Still::Exr => output::exr(f, &image),
        })?;
        Ok(format!("saved {} ({w}x{h})", path.display()))
    }

    fn save_preset(&mut self) -> anyhow::Result<String> {
        let path = PathBuf::from(&self.state.preset_path);
        let text = Preset::capture(self.material, &self.values).to_toml();
        output::atomic(&path, |f| Ok(f.write_all(text.as_bytes())?))?;
        Ok(format!("saved {}", path.display()))
    }

    fn load_preset(&mut self) -> anyhow::Result<String> {
        let path = PathBuf::from(&self.state.preset_path);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?;
        let preset = Preset::parse(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        let material = worley_materials::get(&preset.material)?;
        let values = preset.values(material)?;
        self.switch(material.name());
        self.values = values;
        Ok(format!("loaded {}", path.display()))
    }

    fn wgsl(&self) -> anyhow::Result<String> {
        let shader = wgsl::compute(self.material.program(), "p", 2)?;
        match export::export(&shader, export::Lang::Wgsl)? {
            export::ShaderCode::Text(text) => Ok(text),
            export::ShaderCode::SpirV(_) => anyhow::bail!("WGSL came out as SPIR-V"),
        }
    }

    /// In a screenshot run: counts frames down, asks for the screenshot, saves it and closes.
    fn screenshot_step(&mut self, ctx: &egui::Context) {
        let Some(shot) = &mut self.screenshot else { return };
        ctx.request_repaint();
        if shot.frames_left > 0 {
            shot.frames_left -= 1;
            return;
        }
        if !shot.requested {
            let slot = shot.image.clone();
            ctx.request_screenshot(move |image| *slot.lock().expect("screenshot slot") = Some(image));
            shot.requested = true;
            return;
        }
        let Some(image) = shot.image.lock().expect("screenshot slot").take() else { return };
        let result = save_rgba(&shot.path, &image);
        match result {
            Ok(()) => {
                if let Some(r) = self.canvas {
                    println!("canvas {} {} {} {}", r.min.x, r.min.y, r.width(), r.height());
                }
                println!("fps {:.2}", self.clock.fps());
                println!("backend {}", self.display.describe());
            }
            Err(e) => {
                *self.outcome.lock().expect("outcome") = Some(format!("{e:#}"));
            }
        }
        self.screenshot = None;
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }

    /// Saves the state, if this run keeps one.
    pub fn save_state(&self) {
        if let Some(path) = &self.state_path
            && let Err(e) = self.state().save(path)
        {
            eprintln!("worley-viewer: cannot save the state: {e:#}");
        }
    }
}

/// A labelled text field holding a file name.
fn path_field(ui: &mut egui::Ui, label: &str, path: &mut String, hint: &str) {
    let label = ui.label(label);
    ui.text_edit_singleline(path).labelled_by(label.id).on_hover_text(hint);
}

/// Writes an RGBA image as an 8-bit PNG, all or nothing.
fn save_rgba(path: &Path, image: &egui::ColorImage) -> anyhow::Result<()> {
    let [w, h] = image.size;
    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    output::atomic(path, |f| {
        let encoder = ::image::codecs::png::PngEncoder::new(f);
        ::image::ImageEncoder::write_image(
            encoder,
            &bytes,
            w as u32,
            h as u32,
            ::image::ExtendedColorType::Rgba8,
        )?;
        Ok(())
    })
}

impl eframe::App for Viewer {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        self.save_state();
    }
}

/// Frames per second over the last second.
#[derive(Default)]
struct FrameClock {
    frames: std::collections::VecDeque<Instant>,
}

impl FrameClock {
    fn tick(&mut self) {
        let now = Instant::now();
        self.frames.push_back(now);
        while self.frames.front().is_some_and(|t| now.duration_since(*t).as_secs_f32() > 1.0) {
            self.frames.pop_front();
        }
    }

    fn fps(&self) -> f32 {
        match (self.frames.front(), self.frames.back()) {
            (Some(a), Some(b)) if self.frames.len() > 1 => {
                (self.frames.len() - 1) as f32 / b.duration_since(*a).as_secs_f32().max(1e-6)
            }
            _ => 0.0,
        }
    }
}
