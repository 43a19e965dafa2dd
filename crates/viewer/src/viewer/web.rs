//! The viewer in a browser (feature `web`, `wasm32`): the page's canvas instead of a window, the device found
//! asynchronously (WebGPU where the browser has it, else WebGL2), files opened through the page's file picker or
//! dropped on it, saves as downloads, no recordings. The page (web/index.html) reads [`dorsal_status`] to hide its
//! loading indicator, and its browser test reads it too.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::path::Path;
use std::sync::Arc;

use anyhow::{anyhow, Result};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use winit::event_loop::ActiveEventLoop;
use winit::platform::web::{WindowAttributesExtWebSys, WindowExtWebSys};
use winit::window::{Window, WindowAttributes};

use super::surface::{connect, Pending, TargetMemory};
use crate::render::gpu::Gpu;
use crate::ui::Platform;
use dorsal_core::engine::program::Maneuver;
use dorsal_core::model::vehicle::Vehicle;
use dorsal_lab::lab::session::Session;

/// A page opens files through the browser's picker and has no recording layer.
pub const CAPABILITIES: Platform = Platform {
    paths: false,
    recordings: false,
};

/// The id of the page's canvas.
const CANVAS_ID: &str = "dorsal-canvas";
/// The id of the page's hidden file input.
const FILE_INPUT_ID: &str = "dorsal-open";

thread_local! {
    /// The app's status after its last frame, as JSON (see `App::status`).
    static STATUS: RefCell<String> = RefCell::new("{}".to_string());
    /// Files the page read for the app (name, contents), oldest first.
    static OPENED: RefCell<VecDeque<(String, String)>> = const { RefCell::new(VecDeque::new()) };
    /// Whether the page's script switched the lab to the floor's frames ([`dorsal_floor`]).
    static FLOOR_ASKED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// The app's status after its last frame, as JSON: `frames_presented`, `maneuver`, `rudder_deg`,
/// `predicted_yaw_rate_deg_s`, `heading_deg`, `viewport_px`, `backend`, `error`, …
#[wasm_bindgen]
pub fn dorsal_status() -> String {
    STATUS.with(|s| s.borrow().clone())
}

/// Switches the lab to the present-only floor's frames (`on`) or back to its own, in the same page: how the
/// browser test measures the lab's frame rate against the floor's in turns, on one browser and one machine state.
#[wasm_bindgen]
pub fn dorsal_floor(on: bool) {
    FLOOR_ASKED.with(|f| f.set(on));
}

/// Hands the app a file the page read (picked or dropped): its name and its text.
#[wasm_bindgen]
pub fn dorsal_open(name: String, text: String) {
    OPENED.with(|o| o.borrow_mut().push_back((name, text)));
}

/// The page's canvas (it sizes itself with the page; winit follows it, device-pixel-ratio aware).
pub fn window_attributes(_size: (u32, u32)) -> WindowAttributes {
    let canvas = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(CANVAS_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok());
    let append = canvas.is_none();
    Window::default_attributes()
        .with_canvas(canvas)
        .with_append(append)
        .with_prevent_default(true)
        .with_focusable(true)
}

/// Connects `window` to a device in the background: WebGPU if the browser has an adapter for it, else WebGL2.
pub fn connect_window(_event_loop: &ActiveEventLoop, window: Arc<Window>, pending: Pending) {
    wasm_bindgen_futures::spawn_local(async move {
        // One backend only: a canvas has one kind of context, and a WebGL2 surface made beside a WebGPU one takes
        // the canvas from it.
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        let backends = if wgpu::util::is_browser_webgpu_supported().await {
            Some(wgpu::Backends::BROWSER_WEBGPU)
        } else {
            opaque_webgl2_context(&window).then_some(wgpu::Backends::GL)
        };
        let connected = match backends {
            Some(backends) => {
                desc.backends = backends;
                connect(wgpu::Instance::new(desc), window.clone()).await
            }
            None => Err(anyhow!(
                "this browser gives the page neither WebGPU nor a WebGL2 context. Try a current Chrome, Edge, \
                 Firefox or Safari, or turn hardware acceleration on"
            )),
        };
        *pending.borrow_mut() = Some(connected);
        window.request_redraw();
    });
}

/// Makes the canvas's WebGL2 context before wgpu asks for one (a canvas keeps the context first made, with its
/// attributes): opaque and without a depth buffer of its own. The lab paints every pixel, and wgpu draws into
/// textures of its own and blits them onto the canvas; an opaque canvas spares the browser's compositor a blend of
/// the page under it (on SwiftShader, 10–15 % more frames per second). False where the browser gives none: the
/// page's only check that WebGL2 works (a throwaway context to test it took 0.4 s on SwiftShader, and 0.15 s more to
/// be torn down).
fn opaque_webgl2_context(window: &Window) -> bool {
    let Some(canvas) = window.canvas() else { return false };
    let options = js_sys::Object::new();
    for key in ["antialias", "alpha", "depth", "stencil"] {
        let _ = js_sys::Reflect::set(&options, &key.into(), &JsValue::FALSE);
    }
    matches!(canvas.get_context_with_context_options("webgl2", &options), Ok(Some(_)))
}

/// Shows an error that ends the app on the page (and in the console).
pub fn fail(error: &anyhow::Error) {
    let message = format!("dorsal: {error:#}");
    web_sys::console::error_1(&message.clone().into());
    let shown = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("dorsal-message"));
    if let Some(element) = shown {
        element.set_text_content(Some(&message));
        let _ = element.set_attribute("class", "error");
    }
    STATUS.with(|s| *s.borrow_mut() = serde_json::json!({ "error": message }).to_string());
}

/// Whether the page asks for the present-only floor (`?floor` in its address): every frame clears the canvas and
/// presents it, no lab, no panels, no scene, so that the browser test can measure the lab's frame rate and first
/// frame against what this browser and machine give a canvas that does nothing.
pub fn floor_page() -> bool {
    web_sys::window()
        .and_then(|w| w.location().search().ok())
        .and_then(|q| web_sys::UrlSearchParams::new_with_str(&q).ok())
        .is_some_and(|p| p.has("floor"))
}

/// Whether the page's script asked for the floor's frames now (`window.dorsal.floor(true)`, [`dorsal_floor`]).
pub fn floor_asked() -> bool {
    FLOOR_ASKED.with(|f| f.get())
}

/// A line for the browser's console.
pub fn log(line: &str) {
    web_sys::console::log_1(&line.into());
}

/// Publishes the app's status for the page, each frame once the lab has moved on.
pub fn frame_started(status: &dyn Fn() -> serde_json::Value) {
    let status = status().to_string();
    STATUS.with(|s| *s.borrow_mut() = status);
}

/// What the canvas's surface holds at the start of a frame: on WebGL2 the last frame (see
/// [`TargetMemory::KeptSurface`]); a WebGPU canvas hands out a new texture each frame.
pub fn surface_memory(gpu: &Gpu) -> TargetMemory {
    if gpu.adapter.get_info().backend == wgpu::Backend::Gl {
        TargetMemory::KeptSurface
    } else {
        TargetMemory::Forgotten
    }
}

/// Opens the browser's file picker (the page's hidden file input hands the file to [`dorsal_open`]).
pub fn ask_open() {
    let input = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(FILE_INPUT_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok());
    if let Some(input) = input {
        input.click();
    }
}

/// The oldest file the page read and the app has not opened yet.
pub fn take_opened() -> Option<(String, String)> {
    OPENED.with(|o| o.borrow_mut().pop_front())
}

/// Downloads `bytes` as `name`; the status line.
pub fn save(name: &str, what: &str, mime: &str, bytes: &[u8]) -> Result<String> {
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)
        .map_err(|e| anyhow!("{what}: cannot make a download: {e:?}"))?;
    download(&blob, name).map_err(|e| anyhow!("{what}: cannot download: {e:?}"))?;
    Ok(format!("downloaded {name}"))
}

/// Offers `blob` as a download named `name`.
fn download(blob: &web_sys::Blob, name: &str) -> Result<(), JsValue> {
    let url = web_sys::Url::create_object_url_with_blob(blob)?;
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let anchor: web_sys::HtmlAnchorElement = document.create_element("a")?.dyn_into()?;
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    web_sys::Url::revoke_object_url(&url)
}

/// The page has no recording layer (the desktop build saves `.rrd` files).
pub fn save_recording(_session: &Session, _maneuver_file: &str, _name: &str) -> Result<String> {
    Err(anyhow!(
        "recordings are saved by the desktop build (`dorsal view`); the page saves CSV and maneuver files"
    ))
}

/// Downloads the canvas as it was just presented, as `name`; the status line.
pub fn canvas_screenshot(window: &Window, name: &str) -> Result<String> {
    let canvas = window
        .canvas()
        .ok_or_else(|| anyhow!("screenshot: the page has no canvas"))?;
    let file = name.to_string();
    let callback = Closure::once_into_js(move |blob: Option<web_sys::Blob>| {
        if let Some(blob) = blob {
            let _ = download(&blob, &file);
        }
    });
    canvas
        .to_blob(callback.unchecked_ref())
        .map_err(|e| anyhow!("screenshot: {e:?}"))?;
    Ok(format!("downloaded {name}"))
}

/// The vehicle a maneuver or scenario file names: a preset (a page has no files beside the one it opened).
pub fn maneuver_vehicle(maneuver: &Maneuver, _file: &Path) -> Result<Vehicle> {
    let base = Vehicle::preset(&maneuver.vehicle.preset).map_err(|_| {
        anyhow!(
            "maneuver field `vehicle.preset` = {:?}: the page knows the presets only; open the vehicle file, then \
             the maneuver on it",
            maneuver.vehicle.preset
        )
    })?;
    Ok(maneuver.vehicle.apply_to(&base)?)
}
