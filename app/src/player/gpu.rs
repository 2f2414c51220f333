//! The GPU backend of the segment player (wgpu): WebGPU where the browser gives an adapter,
//! wgpu's WebGL2 backend otherwise. It draws a [`Scene`]'s shapes as one triangle list with 4×
//! MSAA and the step's frame as a nearest-filtered texture; text goes to the 2D overlay canvas.
//! Any failure here (no adapter, a lost device) is reported so the player falls back to the 2D
//! canvas instead of going blank.

use std::sync::Arc;

use web_sys::HtmlCanvasElement;
use wgpu::util::DeviceExt;

use super::scene::Scene;
use super::tess::{Vertex, tessellate};

/// Which drawing path a player uses; shown in the UI so a slow or odd-looking player can be
/// explained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    WebGpu,
    WebGl2,
    Canvas2d,
}

impl Backend {
    pub fn label(self) -> &'static str {
        match self {
            Backend::WebGpu => "WebGPU",
            Backend::WebGl2 => "WebGL2",
            Backend::Canvas2d => "2D canvas",
        }
    }

    /// The value of the player's `data-backend` attribute.
    pub fn slug(self) -> &'static str {
        match self {
            Backend::WebGpu => "webgpu",
            Backend::WebGl2 => "webgl2",
            Backend::Canvas2d => "canvas2d",
        }
    }
}

const SHADER: &str = r#"
struct View { size: vec2<f32>, pad: vec2<f32> };
@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var frame_tex: texture_2d<f32>;
@group(0) @binding(2) var frame_sampler: sampler;

struct VOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs(@location(0) pos: vec2<f32>, @location(1) uv: vec2<f32>, @location(2) color: vec4<f32>) -> VOut {
    var o: VOut;
    o.pos = vec4<f32>(pos.x / view.size.x * 2.0 - 1.0, 1.0 - pos.y / view.size.y * 2.0, 0.0, 1.0);
    o.uv = uv;
    o.color = color;
    return o;
}

@fragment
fn fs(i: VOut) -> @location(0) vec4<f32> {
    // Sampled unconditionally (textureSampleLevel has no uniformity rule) and selected after.
    let t = textureSampleLevel(frame_tex, frame_sampler, max(i.uv, vec2<f32>(0.0)), 0.0);
    return select(i.color, t * i.color, i.uv.x >= 0.0);
}
"#;

const MSAA: u32 = 4;

/// A frame image waiting to be drawn: RGBA8 pixels and their size, with a key so an unchanged
/// frame is not uploaded again.
pub struct FrameImage<'a> {
    pub key: (i64, usize),
    pub rgba: &'a [u8],
    pub width: u32,
    pub height: u32,
}

pub struct Gpu {
    backend: Backend,
    /// Why faster paths were not taken, e.g. "WebGPU: its self-test failed (…)".
    notes: String,
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    sampler: wgpu::Sampler,
    samples: u32,
    /// The multisampled target, recreated with the surface size.
    msaa: Option<wgpu::TextureView>,
    /// The current frame texture, its key and size; a 1×1 white one when the scene has no image.
    texture: (wgpu::Texture, Option<(i64, usize)>),
    bind_group: wgpu::BindGroup,
    vertices: Option<(wgpu::Buffer, u64)>,
    /// Set by the uncaptured-error handler; the player then falls back to the 2D canvas.
    failed: Arc<std::sync::atomic::AtomicBool>,
}

impl Gpu {
    /// Opens a GPU context on `canvas`: WebGPU first, then WebGL2. On error the canvas may have
    /// been claimed by a context, so the caller draws on a different canvas.
    /// `on_fail` is called when the device is lost or reports an error between draws.
    pub async fn new(
        canvas: &HtmlCanvasElement,
        allow_webgpu: bool,
        on_fail: impl Fn() + Send + Sync + Clone + 'static,
    ) -> Result<Self, String> {
        let width = canvas.width().max(1);
        let height = canvas.height().max(1);
        let mut reasons = Vec::new();
        if !allow_webgpu {
            // An earlier failure already said why.
        } else if has_navigator_gpu() {
            let webgpu = wgpu::Backends::BROWSER_WEBGPU;
            match open(canvas, webgpu, width, height, on_fail.clone()).await {
                Ok(g) => return Ok(g),
                Err(e) => reasons.push(format!("WebGPU: {e}")),
            }
        } else {
            reasons.push("WebGPU: not offered by this browser".into());
        }
        match open(canvas, wgpu::Backends::GL, width, height, on_fail).await {
            Ok(mut g) => {
                g.notes = reasons.join("; ");
                Ok(g)
            }
            Err(e) => {
                reasons.push(format!("WebGL2: {e}"));
                Err(reasons.join("; "))
            }
        }
    }

    /// Why a faster backend was not used (empty when none was skipped).
    pub fn notes(&self) -> &str {
        &self.notes
    }

    pub fn backend(&self) -> Backend {
        self.backend
    }

    pub fn failed(&self) -> bool {
        self.failed.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Draws `scene` at `css` size into a `px`-sized backing store.
    pub fn draw(
        &mut self,
        scene: &Scene,
        image: Option<FrameImage<'_>>,
        css: (f32, f32),
        px: (u32, u32),
    ) -> Result<(), String> {
        let px = (px.0.max(1), px.1.max(1));
        if (self.config.width, self.config.height) != px || self.msaa.is_none() {
            self.config.width = px.0;
            self.config.height = px.1;
            self.surface.configure(&self.device, &self.config);
            self.msaa = (self.samples > 1).then(|| self.msaa_target(px));
        }
        self.queue.write_buffer(
            &self.uniform,
            0,
            bytemuck::cast_slice(&[css.0.max(1.0), css.1.max(1.0), 0.0, 0.0]),
        );
        if let Some(img) = image {
            self.upload(img);
        }
        let verts = tessellate(scene);
        self.ensure_vertices(&verts);

        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.device, &self.config);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err("surface validation error".into());
            }
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let [r, g, b, a] = scene.background.map(f64::from);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("player"),
            });
        {
            let (target, resolve) = match &self.msaa {
                Some(ms) => (ms, Some(&view)),
                None => (&view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("player"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if let Some((buf, _)) = &self.vertices
                && !verts.is_empty()
            {
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &self.bind_group, &[]);
                pass.set_vertex_buffer(0, buf.slice(..));
                pass.draw(0..verts.len() as u32, 0..1);
            }
        }
        self.queue.submit([encoder.finish()]);
        self.queue.present(frame);
        if self.failed() {
            return Err("the GPU reported an error".into());
        }
        Ok(())
    }

    fn msaa_target(&self, (w, h): (u32, u32)) -> wgpu::TextureView {
        self.device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("msaa"),
                size: wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: self.samples,
                dimension: wgpu::TextureDimension::D2,
                format: self.config.format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&wgpu::TextureViewDescriptor::default())
    }

    fn upload(&mut self, img: FrameImage<'_>) {
        if self.texture.1 == Some(img.key) {
            return;
        }
        let size = self.texture.0.size();
        if (size.width, size.height) != (img.width, img.height) {
            self.texture.0 = frame_texture(&self.device, img.width, img.height);
            self.bind_group = bind_group(
                &self.device,
                &self.layout,
                &self.uniform,
                &self.texture.0,
                &self.sampler,
            );
        }
        self.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture.0,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            img.rgba,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * img.width),
                rows_per_image: Some(img.height),
            },
            wgpu::Extent3d {
                width: img.width,
                height: img.height,
                depth_or_array_layers: 1,
            },
        );
        self.texture.1 = Some(img.key);
    }

    fn ensure_vertices(&mut self, verts: &[Vertex]) {
        if verts.is_empty() {
            return;
        }
        let bytes: &[u8] = bytemuck::cast_slice(verts);
        let need = bytes.len() as u64;
        match &self.vertices {
            Some((buf, cap)) if *cap >= need => self.queue.write_buffer(buf, 0, bytes),
            _ => {
                // Grown to the next power of two so scrubbing through a segment settles fast.
                let cap = need.next_power_of_two().max(4096);
                let buf = self.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("vertices"),
                    size: cap,
                    usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                self.queue.write_buffer(&buf, 0, bytes);
                self.vertices = Some((buf, cap));
            }
        }
    }
}

fn has_navigator_gpu() -> bool {
    let nav = leptos::prelude::window().navigator();
    js_sys::Reflect::get(&nav, &"gpu".into()).is_ok_and(|g| !g.is_undefined() && !g.is_null())
}

async fn open(
    canvas: &HtmlCanvasElement,
    backends: wgpu::Backends,
    width: u32,
    height: u32,
    on_fail: impl Fn() + Send + Sync + Clone + 'static,
) -> Result<Gpu, String> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let webgpu = backends.contains(wgpu::Backends::BROWSER_WEBGPU);
    // WebGPU adapters do not depend on the canvas, so ask before claiming it: a canvas that got
    // a "webgpu" context can no longer become WebGL2. WebGL needs the surface first.
    let (adapter, surface) = if webgpu {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions::default())
            .await
            .map_err(|_| "the browser offers no adapter".to_string())?;
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| e.to_string())?;
        (adapter, surface)
    } else {
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|_| "the browser gives no WebGL2 context".to_string())?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                compatible_surface: Some(&surface),
                ..Default::default()
            })
            .await
            .map_err(|e| e.to_string())?;
        (adapter, surface)
    };
    let limits = if webgpu {
        wgpu::Limits::downlevel_defaults()
    } else {
        wgpu::Limits::downlevel_webgl2_defaults()
    }
    .using_resolution(adapter.limits());
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("player"),
            required_limits: limits,
            ..Default::default()
        })
        .await
        .map_err(|e| e.to_string())?;
    if webgpu {
        // Some browsers hand out a WebGPU adapter that cannot run work (headless Chromium's
        // software adapter loses its instance on the first submit). Prove a round trip before
        // claiming the canvas, which could then no longer fall back to WebGL2.
        self_test(&device, &queue)
            .await
            .map_err(|e| format!("its self-test failed ({e})"))?;
    }
    let failed = Arc::new(std::sync::atomic::AtomicBool::new(false));
    {
        let (failed, on_fail) = (failed.clone(), on_fail.clone());
        // The default handler panics, and a panic aborts the whole app in WASM.
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            leptos::logging::error!("player GPU error: {e}");
            failed.store(true, std::sync::atomic::Ordering::Relaxed);
            on_fail();
        }));
    }
    {
        let failed = failed.clone();
        device.set_device_lost_callback(move |_, message| {
            leptos::logging::warn!("player GPU device lost: {message}");
            failed.store(true, std::sync::atomic::Ordering::Relaxed);
            on_fail();
        });
    }

    let caps = surface.get_capabilities(&adapter);
    // A non-sRGB target keeps colours byte-identical to the 2D canvas (the scene's colours are
    // sRGB values already).
    let format = caps
        .formats
        .iter()
        .copied()
        .find(|f| !f.is_srgb())
        .or_else(|| caps.formats.first().copied())
        .ok_or("the surface offers no format")?;
    let alpha_mode = if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::Opaque) {
        wgpu::CompositeAlphaMode::Opaque
    } else {
        caps.alpha_modes.first().copied().unwrap_or_default()
    };
    let config = wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        format,
        color_space: wgpu::SurfaceColorSpace::Auto,
        width,
        height,
        desired_maximum_frame_latency: 2,
        present_mode: caps
            .present_modes
            .first()
            .copied()
            .unwrap_or(wgpu::PresentMode::Fifo),
        alpha_mode,
        view_formats: vec![],
    };
    surface.configure(&device, &config);
    let samples = if adapter
        .get_texture_format_features(format)
        .flags
        .sample_count_supported(MSAA)
    {
        MSAA
    } else {
        1
    };

    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("player"),
        source: wgpu::ShaderSource::Wgsl(SHADER.into()),
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("player"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("player"),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("player"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Float32x4],
            })],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("view"),
        contents: bytemuck::cast_slice(&[1.0f32, 1.0, 0.0, 0.0]),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    });
    // Dataset frames are tiny (e.g. 64×64): nearest filtering shows crisp pixels, not a blur.
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("frame"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Nearest,
        min_filter: wgpu::FilterMode::Nearest,
        ..Default::default()
    });
    let white = frame_texture(&device, 1, 1);
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &white,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        &[255; 4],
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4),
            rows_per_image: Some(1),
        },
        wgpu::Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
    );
    let bind_group = bind_group(&device, &layout, &uniform, &white, &sampler);
    let backend = if webgpu {
        Backend::WebGpu
    } else {
        Backend::WebGl2
    };
    Ok(Gpu {
        backend,
        notes: String::new(),
        surface,
        device,
        queue,
        config,
        pipeline,
        layout,
        uniform,
        sampler,
        samples,
        msaa: None,
        texture: (white, None),
        bind_group,
        vertices: None,
        failed,
    })
}

/// Clears a 1×1 texture to red on the GPU and reads it back.
async fn self_test(device: &wgpu::Device, queue: &wgpu::Queue) -> Result<(), String> {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("self-test"),
        size: wgpu::Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("self-test"),
        size: 256,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("self-test"),
    });
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("self-test"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: &view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::RED),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(256),
                rows_per_image: Some(1),
            },
        },
        wgpu::Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
    );
    queue.submit([encoder.finish()]);
    let done = std::rc::Rc::new(std::cell::RefCell::new(None));
    {
        let done = done.clone();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            *done.borrow_mut() = Some(r);
        });
    }
    // A working adapter answers within a frame or two; a broken one may never answer.
    for _ in 0..40 {
        sleep_ms(50).await;
        let Some(result) = done.borrow_mut().take() else {
            continue;
        };
        result.map_err(|e| e.to_string())?;
        let pixel = buffer
            .get_mapped_range(0..4)
            .map_err(|e| e.to_string())?
            .to_vec();
        buffer.unmap();
        return if pixel == [255, 0, 0, 255] {
            Ok(())
        } else {
            Err(format!("read back {pixel:?} instead of red"))
        };
    }
    Err("no answer in 2 s".into())
}

async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        let _ = leptos::prelude::window()
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms);
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

fn frame_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("frame"),
        size: wgpu::Extent3d {
            width: width.max(1),
            height: height.max(1),
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniform: &wgpu::Buffer,
    texture: &wgpu::Texture,
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("player"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&view),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(sampler),
            },
        ],
    })
}
