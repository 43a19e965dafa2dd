//! The wgpu renderer of the 3D scene: the vehicle, its fins, the trajectory trail, a seabed grid and the force
//! arrows. It draws into any colour target (a window's surface or an offscreen texture); it knows nothing of egui
//! or winit.

pub mod camera;
pub mod frame;
pub mod gpu;
pub mod offscreen;
pub mod scene;
