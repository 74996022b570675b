//! Finding an adapter and a device.

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use crate::block_on;

/// What can go wrong on the GPU.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter could be found.
    #[error(
        "no GPU adapter found ({0}); install a Vulkan driver (on Debian: apt-get install mesa-vulkan-drivers) or use the CPU backend"
    )]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the GPU adapter `{adapter}` refused a device: {message}")]
    Device {
        /// The adapter's name.
        adapter: String,
        /// wgpu's message.
        message: String,
    },
    /// The program could not become a compute shader.
    #[error(transparent)]
    Shade(#[from] worley_shade::ShadeError),
    /// wgpu rejected the shader or pipeline, or a submission failed.
    #[error("GPU error: {0}")]
    Wgpu(String),
    /// A grid too large to dispatch even in tiles.
    #[error("the grid {size:?} is too large for this device ({why})")]
    TooLarge {
        /// The grid's size.
        size: [u32; 3],
        /// Which limit.
        why: String,
    },
}

/// The adapter in use, in words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterSummary {
    /// The adapter's name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    /// The backend, e.g. `vulkan`.
    pub backend: String,
    /// The kind of device, e.g. `Cpu` or `DiscreteGpu`.
    pub device_type: String,
    /// Driver and version.
    pub driver: String,
    /// Whether GPU timestamps are available.
    pub timestamps: bool,
}

impl std::fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({}, {}, {})", self.name, self.backend, self.device_type, self.driver)
    }
}

/// A device and queue, with the compute pipelines made on it. Cloning is cheap and shares the
/// device and its pipeline cache.
#[derive(Clone)]
pub struct Gpu {
    instance: wgpu::Instance,
    adapter: wgpu::Adapter,
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    pub(crate) limits: wgpu::Limits,
    summary: AdapterSummary,
    pipelines: Arc<Mutex<HashMap<String, Arc<wgpu::ComputePipeline>>>>,
    created: Arc<AtomicUsize>,
    errors: Arc<Mutex<Option<String>>>,
}

impl std::fmt::Debug for Gpu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Gpu").field("adapter", &self.summary).finish_non_exhaustive()
    }
}

fn pick_adapter(instance: &wgpu::Instance, backends: wgpu::Backends) -> Result<wgpu::Adapter, GpuError> {
    if let Ok(want) = std::env::var("WGPU_ADAPTER_NAME") {
        let want = want.to_lowercase();
        let adapters = block_on(instance.enumerate_adapters(backends));
        let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
        return adapters.into_iter().find(|a| a.get_info().name.to_lowercase().contains(&want)).ok_or_else(
            || GpuError::NoAdapter(format!("WGPU_ADAPTER_NAME={want:?} matches none of {names:?}")),
        );
    }
    block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::from_env().unwrap_or(wgpu::PowerPreference::HighPerformance),
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .map_err(|e| GpuError::NoAdapter(e.to_string()))
}

impl Gpu {
    /// Finds an adapter (honouring `WGPU_BACKEND` and `WGPU_ADAPTER_NAME`; without
    /// `WGPU_BACKEND`, Vulkan, Metal or DX12, not OpenGL) and opens a device with timestamps
    /// where available.
    pub fn new() -> Result<Gpu, GpuError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        // OpenGL only when asked for: its compute support is partial, and a GL adapter found
        // headless cannot present to a window.
        if std::env::var_os("WGPU_BACKEND").is_none() {
            desc.backends &= wgpu::Backends::PRIMARY;
        }
        let backends = desc.backends;
        let instance = wgpu::Instance::new(desc);
        let adapter = pick_adapter(&instance, backends)?;
        let info = adapter.get_info();
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let required_features =
            if timestamps { wgpu::Features::TIMESTAMP_QUERY } else { wgpu::Features::empty() };
        let limits = adapter.limits();
        let (device, queue) = block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("worley"),
            required_features,
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device { adapter: info.name.clone(), message: e.to_string() })?;
        let errors: Arc<Mutex<Option<String>>> = Arc::new(Mutex::new(None));
        let slot = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            slot.lock().expect("error slot").get_or_insert(e.to_string());
        }));
        let summary = AdapterSummary {
            name: info.name,
            backend: info.backend.to_string(),
            device_type: format!("{:?}", info.device_type),
            driver: format!("{} {}", info.driver, info.driver_info).trim().to_string(),
            timestamps,
        };
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            limits,
            summary,
            pipelines: Arc::default(),
            created: Arc::default(),
            errors,
        })
    }

    /// The wgpu instance, adapter, device and queue, for a renderer that should draw on the
    /// same device (a window sampling what the pipelines write).
    #[must_use]
    pub fn handles(&self) -> (wgpu::Instance, wgpu::Adapter, wgpu::Device, wgpu::Queue) {
        (self.instance.clone(), self.adapter.clone(), self.device.clone(), self.queue.clone())
    }

    /// The device.
    #[must_use]
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The adapter in use.
    #[must_use]
    pub fn adapter(&self) -> &AdapterSummary {
        &self.summary
    }

    /// How many compute pipelines this device has compiled (each distinct shader once).
    #[must_use]
    pub fn pipelines_created(&self) -> usize {
        self.created.load(Ordering::Relaxed)
    }

    /// The cached pipeline for `source`, compiling it on first use.
    pub(crate) fn pipeline(&self, source: &str) -> Result<Arc<wgpu::ComputePipeline>, GpuError> {
        let mut cache = self.pipelines.lock().expect("pipeline cache");
        if let Some(p) = cache.get(source) {
            return Ok(p.clone());
        }
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("worley program"),
            source: wgpu::ShaderSource::Wgsl(std::borrow::Cow::Borrowed(source)),
        });
        let pipeline = self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("worley program"),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            cache: None,
        });
        if let Some(e) = block_on(scope.pop()) {
            return Err(GpuError::Wgpu(e.to_string()));
        }
        self.created.fetch_add(1, Ordering::Relaxed);
        let p = Arc::new(pipeline);
        cache.insert(source.to_string(), p.clone());
        Ok(p)
    }

    /// Takes an error reported outside any error scope, if one happened.
    pub(crate) fn take_error(&self) -> Option<String> {
        self.errors.lock().expect("error slot").take()
    }
}

/// A device for tests: `Ok(None)` (with a message) when no adapter exists, unless
/// `WORLEY_REQUIRE_GPU=1`, in which case a missing adapter is an error.
pub fn test_gpu() -> Result<Option<Gpu>, GpuError> {
    match Gpu::new() {
        Ok(g) => Ok(Some(g)),
        Err(e @ GpuError::NoAdapter(_)) if std::env::var("WORLEY_REQUIRE_GPU").as_deref() != Ok("1") => {
            eprintln!("skipping a GPU test: {e}");
            Ok(None)
        }
        Err(e) => Err(e),
    }
}
