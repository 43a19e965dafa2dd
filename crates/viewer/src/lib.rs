//! dorsal's viewer (feature `gpu`, on by default): the renderer (`render`, wgpu), the UI (`ui`, egui) and the
//! lab's window (`viewer`, native with winit or a web page with feature `web`), drawing the lab (`dorsal-lab`) and
//! the core's runs (`dorsal-core`). Without `gpu` the crate is empty, so that a headless build of the workspace
//! compiles no GPU or window crate.

#[cfg(feature = "gpu")]
pub mod render;
#[cfg(feature = "gpu")]
pub mod ui;
#[cfg(feature = "gpu")]
pub mod viewer;
