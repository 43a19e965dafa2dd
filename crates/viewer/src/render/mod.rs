//! The wgpu renderer: the 3D scene (the vehicle, its fins, the trajectory trails, the seabed grid and water surface,
//! the force arrows) and the egui panels' tessellated triangles. It draws into any colour target (a window's
//! surface or an offscreen texture); it knows nothing of winit.

pub mod camera;
pub mod frame;
pub mod gpu;
pub mod layer;
pub mod offscreen;
pub mod panels;
pub mod scene;
