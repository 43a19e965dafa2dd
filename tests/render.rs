//! Offscreen rendering on whatever adapter the machine has (CI: the CPU Vulkan driver that `.ci/run` installs).
//! Without an adapter these tests say they skipped; with `DORSAL_REQUIRE_RENDER=1` a missing adapter fails them.
#![cfg(feature = "viewer")]

use dorsal::model::forces::Controls;
use dorsal::model::motion::{Model, State};
use dorsal::model::vehicle::{DorsalOverride, Vehicle};
use dorsal::render::camera::OrbitCamera;
use dorsal::render::frame::{build, ArrowOptions, Frame, FrameInput};
use dorsal::render::gpu::Gpu;
use dorsal::render::offscreen::{Image, Offscreen};

const SIZE: (u32, u32) = (480, 320);

fn offscreen(vehicle: &Vehicle) -> Option<Offscreen> {
    match Gpu::headless() {
        Ok(gpu) => Some(Offscreen::new(gpu, SIZE, &vehicle.hull)),
        Err(e) if std::env::var("DORSAL_REQUIRE_RENDER").as_deref() == Ok("1") => {
            panic!("DORSAL_REQUIRE_RENDER=1 but no adapter: {e}")
        }
        Err(e) => {
            eprintln!("skipped: no graphics adapter ({e})");
            None
        }
    }
}

fn finned() -> (Vehicle, Model) {
    let vehicle = DorsalOverride {
        x_m: Some(0.15),
        ..Default::default()
    }
    .apply(&Vehicle::default_remus())
    .unwrap();
    let model = Model::new(&vehicle);
    (vehicle, model)
}

fn frame(model: &Model, controls: Controls, camera: &OrbitCamera, arrows: bool, state: &State) -> Frame {
    let forces = model.forces(state, &controls);
    build(&FrameInput {
        model,
        state,
        controls: &controls,
        dorsal_deploy: 1.0,
        forces: arrows.then_some((
            &forces,
            ArrowOptions {
                visible: [true; 10],
                newtons_per_m: 5.0,
            },
        )),
        trail: &[],
        camera,
        aspect: SIZE.0 as f32 / SIZE.1 as f32,
    })
}

/// Pixels that differ between two images inside a square of half-size `r` around (x, y).
fn differing(a: &Image, b: &Image, (x, y): (f32, f32), r: i32) -> usize {
    let mut n = 0;
    for dy in -r..=r {
        for dx in -r..=r {
            let (px, py) = (x as i32 + dx, y as i32 + dy);
            if px < 0 || py < 0 || px >= a.width as i32 || py >= a.height as i32 {
                continue;
            }
            let (p, q) = (a.pixel(px as u32, py as u32), b.pixel(px as u32, py as u32));
            if p.iter().zip(&q).any(|(u, v)| u.abs_diff(*v) > 8) {
                n += 1;
            }
        }
    }
    n
}

/// Where a body-frame point lands in the image (px).
fn project(frame: &Frame, state: &State, body: [f64; 3]) -> (f32, f32) {
    let world = dorsal::render::frame::world_from_body(state)
        * glam::Vec4::new(body[0] as f32, body[1] as f32, body[2] as f32, 1.0);
    let clip = frame.clip_from_world * world;
    let ndc = clip / clip.w;
    ((ndc.x + 1.0) * 0.5 * SIZE.0 as f32, (1.0 - ndc.y) * 0.5 * SIZE.1 as f32)
}

#[test]
fn hull_covers_the_frame_centre() {
    let (vehicle, model) = finned();
    let Some(mut r) = offscreen(&vehicle) else { return };
    let state = State::straight(1.4);
    let camera = OrbitCamera {
        distance_m: 2.0,
        ..Default::default()
    };
    let image = r.render(&frame(&model, Controls::default(), &camera, false, &state));
    let centre = image.pixel(SIZE.0 / 2, SIZE.1 / 2);
    let corner = image.pixel(2, 2);
    assert!(
        centre[0] > 120 && centre[1] > 90 && centre[2] < centre[0],
        "the yellow hull: {centre:?}"
    );
    assert!(corner[2] > corner[0], "the water background in the corner: {corner:?}");
}

#[test]
fn rudder_and_fin_changes_change_the_image_where_the_fins_are() {
    let (vehicle, model) = finned();
    let Some(mut r) = offscreen(&vehicle) else { return };
    let state = State::straight(1.4);
    // Look at the vehicle from above and astern, so the rudder and the dorsal fin are both in view.
    let camera = OrbitCamera {
        azimuth_rad: 2.6,
        elevation_rad: 0.6,
        distance_m: 2.2,
        ..Default::default()
    };
    let straight = frame(&model, Controls::default(), &camera, false, &state);
    let base = r.render(&straight);
    let ruddered = r.render(&frame(
        &model,
        Controls {
            rudder_rad: 0.45,
            ..Default::default()
        },
        &camera,
        false,
        &state,
    ));
    let finned = r.render(&frame(
        &model,
        Controls {
            dorsal_rad: 0.6,
            ..Default::default()
        },
        &camera,
        false,
        &state,
    ));
    let rudder_px = project(&straight, &state, [vehicle.rudder.x_m, 0.0, -0.1]);
    let dorsal_px = project(&straight, &state, [vehicle.dorsal_fin.x_m, 0.0, -0.1]);
    let nose_px = project(&straight, &state, [0.55, 0.0, 0.0]);
    assert!(
        differing(&base, &ruddered, rudder_px, 14) > 20,
        "the rudder moved in the image"
    );
    assert_eq!(
        differing(&base, &ruddered, nose_px, 6),
        0,
        "nothing changes at the nose"
    );
    assert!(
        differing(&base, &finned, dorsal_px, 14) > 20,
        "the dorsal fin turned in the image"
    );
    assert_eq!(
        differing(&base, &finned, rudder_px, 4),
        0,
        "the dorsal fin does not move the rudder"
    );
}

#[test]
fn force_arrows_are_drawn() {
    let (vehicle, model) = finned();
    let Some(mut r) = offscreen(&vehicle) else { return };
    let mut state = State::straight(1.3);
    state.velocity_m_s.y = -0.12;
    state.rate_rad_s.z = 0.35;
    let camera = OrbitCamera {
        elevation_rad: 1.2,
        distance_m: 3.0,
        ..Default::default()
    };
    let controls = Controls {
        rudder_rad: 0.17,
        dorsal_rad: -0.17,
        ..Default::default()
    };
    let without = r.render(&frame(&model, controls, &camera, false, &state));
    let with = r.render(&frame(&model, controls, &camera, true, &state));
    let changed = differing(&without, &with, (SIZE.0 as f32 / 2.0, SIZE.1 as f32 / 2.0), 200);
    assert!(changed > 300, "arrows add pixels: {changed}");
    assert_eq!(&with.to_png()[1..4], b"PNG");
}

#[test]
fn no_usable_adapter_is_a_clear_error_that_points_to_the_headless_subcommands() {
    // No Metal on Linux: wgpu finds no adapter, as on a machine without any driver.
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args(["screenshot", "--out", dir.path().join("x.png").to_str().unwrap()])
        .env("WGPU_BACKEND", "metal")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no usable graphics adapter") && stderr.contains("dorsal turn"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "no file left behind");
}

#[test]
fn the_viewer_without_a_display_says_so_and_suggests_the_headless_subcommands() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .arg("view")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no display") && stderr.contains("dorsal turn"),
        "{stderr}"
    );
}
