//! Offscreen rendering on whatever adapter the machine has (CI: the CPU Vulkan driver that `.ci/run` installs).
//! Without an adapter these tests say they skipped; with `DORSAL_REQUIRE_RENDER=1` a missing adapter fails them.

#![cfg(feature = "viewer")]

mod common;

use dorsal::lab::choice::ManeuverKind;
use dorsal::lab::free_body::{plan_forces, PlanLayout};
use dorsal::model::forces::Controls;
use dorsal::model::forces::Family;
use dorsal::model::motion::{Model, State};
use dorsal::model::vehicle::{DorsalOverride, Vehicle};
use dorsal::render::camera::OrbitCamera;
use dorsal::render::frame::{build, ArrowOptions, Frame, FrameInput, GhostInput};
use dorsal::render::gpu::Gpu;
use dorsal::render::offscreen::{Image, Offscreen};
use dorsal::ui::settings::{GhostSetting, ViewerSettings};
use dorsal::viewer::lab::Lab;
use dorsal::viewer::paint::{CaptureTarget, LabCapture, PanelRoute};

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
    let vehicle = common::finned_vehicle();
    let model = Model::new(&vehicle).expect("the vehicle has a model");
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
                visible: [true; Family::COUNT],
                newtons_per_m: 5.0,
            },
        )),
        trail: &[],
        camera,
        aspect: SIZE.0 as f32 / SIZE.1 as f32,
        ghost: None,
        water_surface: None,
        highlight: None,
        ocean: None,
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
fn the_ghost_draws_a_second_translucent_hull_where_its_state_says() {
    let (vehicle, model) = finned();
    let Some(mut r) = offscreen(&vehicle) else { return };
    let state = State::straight(1.4);
    let mut ghost_state = state;
    ghost_state.position_m.y = 1.0;
    ghost_state.attitude_rad.z = 0.3;
    let camera = OrbitCamera {
        elevation_rad: 1.1,
        distance_m: 4.0,
        target_m: glam::Vec3::new(0.0, 0.5, 0.0),
        ..Default::default()
    };
    let alone = frame(&model, Controls::default(), &camera, false, &state);
    let controls = Controls::default();
    let with = build(&FrameInput {
        model: &model,
        state: &state,
        controls: &controls,
        dorsal_deploy: 1.0,
        forces: None,
        trail: &[],
        camera: &camera,
        aspect: SIZE.0 as f32 / SIZE.1 as f32,
        ghost: Some(GhostInput {
            model: &model,
            state: &ghost_state,
            controls: &controls,
            dorsal_deploy: 1.0,
            trail: &[[-3.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        }),
        water_surface: None,
        highlight: None,
        ocean: None,
    });
    let (a, b) = (r.render(&alone), r.render(&with));
    let ghost_px = project(&with, &ghost_state, [0.3, 0.0, 0.0]);
    let main_px = project(&with, &state, [0.3, 0.0, 0.0]);
    assert!(
        differing(&a, &b, ghost_px, 4) > 40,
        "a hull where the ghost's state puts it"
    );
    assert_eq!(differing(&a, &b, main_px, 4), 0, "the vehicle itself is unchanged");
    // Translucent and tinted: the water shows through a pink cast, unlike the opaque yellow hull.
    let (g, m) = (
        b.pixel(ghost_px.0 as u32, ghost_px.1 as u32),
        b.pixel(main_px.0 as u32, main_px.1 as u32),
    );
    assert!(g[2] > g[1] && m[1] > m[2], "ghost {g:?}, vehicle {m:?}");
    // Its trail is drawn too (`state` sits at the origin unrotated, so its body frame is the world's).
    let trail_px = project(&with, &state, [-1.3, 1.0, 0.0]);
    assert!(differing(&a, &b, trail_px, 6) > 0, "{trail_px:?}");
}

fn lab_at(kind: ManeuverKind, t_s: f64, visible: Option<&[Family]>) -> Lab {
    let (vehicle, _) = finned();
    let vehicle = DorsalOverride {
        angle_deg: Some(-10.0),
        ..Default::default()
    }
    .apply(&vehicle)
    .unwrap();
    let mut settings = ViewerSettings::from_vehicle(&vehicle, 10.0);
    settings.choice.kind = kind;
    settings.ghost = GhostSetting::WithoutFin;
    if let Some(families) = visible {
        settings.visible_forces = Family::ALL.map(|f| families.contains(&f));
        settings.free_body_numbers = false;
        settings.show_stability = false;
    }
    let mut lab = Lab::new(vehicle, "remus100-trakht2019".into(), settings).unwrap();
    lab.session.advance(t_s).unwrap();
    lab
}

#[test]
fn the_panel_option_draws_the_panels_around_the_scene() {
    let (vehicle, _) = finned();
    let Some(r) = offscreen(&vehicle) else { return };
    let gpu = r.gpu;
    let mut lab = lab_at(ManeuverKind::Standard("turn"), 12.0, None);
    let camera = dorsal::cli::screenshot::camera(&lab);
    let size = (1280, 720);
    let (panel, _) = LabCapture::new(&gpu, &lab, size).render(&gpu, &mut lab, &camera, 3);
    let mut scene = Offscreen::new(gpu, size, &vehicle.hull);
    let bare = scene.render(&lab.frame(&camera, size.0 as f32 / size.1 as f32));
    // The right-hand panel: egui's grey, not the water.
    let p = panel.pixel(1250, 690);
    let w = bare.pixel(1250, 690);
    assert!(p[0].abs_diff(p[2]) < 6 && p[0] < 60, "panel grey: {p:?}");
    assert!(w[2] > w[0] + 10, "water behind it without --panel: {w:?}");
    let changed = differing(&panel, &bare, (1100.0, 360.0), 150);
    assert!(changed > 20_000, "the panel covers the right: {changed}");
}

#[test]
fn a_plain_target_without_views_or_copies_shows_the_same_lab() {
    // The page's WebGL2 canvas, plain (it presents by a copy), has no sRGB view and takes no copies: the scene's
    // shaders encode its colour and the panels are drawn onto it in place. A native OpenGL swapchain is the same
    // but keeps no pixels: the panels' layer is composited by a draw.
    let (vehicle, _) = finned();
    let Some(r) = offscreen(&vehicle) else { return };
    let gpu = r.gpu;
    let mut lab = lab_at(ManeuverKind::Standard("zigzag"), 6.0, None);
    let camera = dorsal::cli::screenshot::camera(&lab);
    let size = (1280, 720);
    if !dorsal::viewer::paint::supports_view_formats(&gpu) {
        eprintln!(
            "skipped: {} has no view formats (OpenGL): no plain view to compare",
            gpu.describe()
        );
        return;
    }
    let (plain, _) =
        LabCapture::with_target(&gpu, &lab, size, CaptureTarget::Desktop).render(&gpu, &mut lab, &camera, 3);
    let pixels = plain.rgba.len() / 4;
    let mut images = Vec::new();
    for kind in [CaptureTarget::Canvas, CaptureTarget::Swapchain] {
        let (srgb, _) = LabCapture::with_target(&gpu, &lab, size, kind).render(&gpu, &mut lab, &camera, 3);
        let differing = |levels: u8| {
            plain
                .rgba
                .chunks(4)
                .zip(srgb.rgba.chunks(4))
                .filter(|(p, q)| p.iter().zip(q.iter()).any(|(a, b)| a.abs_diff(*b) > levels))
                .count()
        };
        let (near, far) = (differing(3), differing(24));
        eprintln!("{kind:?}: {near} pixels differ by more than 3 levels, {far} by more than 24, of {pixels}");
        // Opaque colours are the same; only what is blended (anti-aliased edges, translucent fills) blends in
        // linear colour instead of gamma.
        assert!(
            near * 10 < pixels,
            "{kind:?}: {near} of {pixels} pixels differ by more than 3 levels"
        );
        assert!(
            far * 100 < 3 * pixels,
            "{kind:?}: {far} of {pixels} pixels differ by more than 24 levels"
        );
        let p = srgb.pixel(1250, 690);
        assert!(
            p[0].abs_diff(p[2]) < 6 && p[0] < 60,
            "{kind:?}: the panel's grey: {p:?}"
        );
        images.push(srgb);
    }
    // The two plain targets draw with the same shaders, the canvas in place (the scene in the pieces the panels
    // leave, each object only where it can reach), the swapchain through the layer: the same pixels.
    let differ = images[0]
        .rgba
        .chunks(4)
        .zip(images[1].rgba.chunks(4))
        .filter(|(p, q)| p != q)
        .count();
    assert!(
        differ < 200,
        "{differ} pixels differ between the canvas and the swapchain"
    );
}

#[test]
fn redrawing_only_what_changed_gives_the_whole_redraw_on_every_target() {
    // The lab playing, the free-body and stability windows open over the scene: after frames that redraw only
    // what changed (into the layer, or in place on the canvas, whose windows the scene pass drew over), the same
    // state drawn once more that way and then wholly gives the same pixels.
    let (vehicle, _) = finned();
    let Some(r) = offscreen(&vehicle) else { return };
    let gpu = r.gpu;
    let open_lab = || {
        let mut lab = lab_at(ManeuverKind::Standard("zigzag"), 4.0, None);
        lab.settings.show_free_body = true;
        lab.settings.show_stability = true;
        lab
    };
    let camera = dorsal::cli::screenshot::camera(&open_lab());
    let mut kinds = vec![
        (CaptureTarget::Canvas, PanelRoute::InPlace),
        (CaptureTarget::Swapchain, PanelRoute::Composite),
    ];
    if dorsal::viewer::paint::supports_view_formats(&gpu) {
        kinds.push((CaptureTarget::Desktop, PanelRoute::Copy));
    }
    for (kind, route) in kinds {
        let mut lab = open_lab();
        let mut partial = LabCapture::with_target(&gpu, &lab, (1280, 720), kind);
        assert_eq!(partial.route(), route, "{kind:?}");
        partial.render(&gpu, &mut lab, &camera, 3);
        for _ in 0..5 {
            lab.session.advance(0.05).unwrap();
            lab.refresh_metrics();
            partial.paint(&gpu, &mut lab, &camera, false);
        }
        // The same state once more, through the partial path and then through the whole redraw.
        partial.paint(&gpu, &mut lab, &camera, false);
        let a = partial.read(&gpu);
        partial.paint(&gpu, &mut lab, &camera, true);
        let b = partial.read(&gpu);
        let differ = a.rgba.chunks(4).zip(b.rgba.chunks(4)).filter(|(p, q)| p != q).count();
        assert!(
            differ < 200,
            "{kind:?}: {differ} pixels differ between the partial and the whole redraw"
        );
    }
}

#[test]
fn a_frame_between_layouts_draws_the_scene_anew_under_the_kept_panels_on_every_target() {
    // A CPU driver lays the panels out at most CPU_PANEL_RATE_HZ times a second: the frames between draw the scene
    // only. After a second of them, the panels are still the last layout's, pixel for pixel, and the scene is the
    // one a whole frame draws at the new time (the vehicle has moved in it).
    let (vehicle, _) = finned();
    let Some(r) = offscreen(&vehicle) else { return };
    let gpu = r.gpu;
    let open_lab = || {
        let mut lab = lab_at(ManeuverKind::Standard("turn"), 4.0, None);
        lab.settings.show_free_body = true;
        lab.settings.show_stability = true;
        lab
    };
    let camera = dorsal::cli::screenshot::camera(&open_lab());
    let mut kinds = vec![CaptureTarget::Canvas, CaptureTarget::Swapchain];
    if dorsal::viewer::paint::supports_view_formats(&gpu) {
        kinds.push(CaptureTarget::Desktop);
    }
    for kind in kinds {
        let mut lab = open_lab();
        let mut capture = LabCapture::with_target(&gpu, &lab, (1280, 720), kind);
        let (laid_out, _) = capture.render(&gpu, &mut lab, &camera, 3);
        for _ in 0..10 {
            lab.session.advance(0.1).unwrap();
            lab.refresh_metrics();
            capture.paint_scene_only(&gpu, &lab, &camera);
        }
        let between = capture.read(&gpu);
        let (rects, viewport) = capture.panel_rects_px();
        let (rects, viewport) = (rects.to_vec(), viewport);
        let mut fresh = LabCapture::with_target(&gpu, &lab, (1280, 720), kind);
        let (whole, _) = fresh.render(&gpu, &mut lab, &camera, 3);
        assert_eq!(fresh.panel_rects_px().1, viewport, "{kind:?}: the same layout");
        let in_panels = |x: u32, y: u32| {
            rects
                .iter()
                .any(|r| x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3])
        };
        let in_scene = |x: u32, y: u32| {
            let (x, y) = (x as f32 + 0.5, y as f32 + 0.5);
            x > viewport[0] && x < viewport[0] + viewport[2] && y > viewport[1] && y < viewport[1] + viewport[3]
        };
        let (mut panels_changed, mut scene_differs, mut scene_moved) = (0, 0, 0);
        for y in 0..720 {
            for x in 0..1280 {
                let i = 4 * (y * 1280 + x) as usize;
                let (b, w, l) = (&between.rgba[i..i + 4], &whole.rgba[i..i + 4], &laid_out.rgba[i..i + 4]);
                if in_panels(x, y) {
                    panels_changed += usize::from(b != l);
                } else if in_scene(x, y) {
                    scene_differs += usize::from(b != w);
                    scene_moved += usize::from(b != l);
                }
            }
        }
        assert_eq!(panels_changed, 0, "{kind:?}: the kept panels changed");
        assert!(
            scene_differs < 200,
            "{kind:?}: {scene_differs} scene pixels differ from a whole frame's"
        );
        assert!(
            scene_moved > 500,
            "{kind:?}: the scene did not move ({scene_moved} pixels)"
        );
    }
}

#[test]
fn the_free_body_arrows_point_and_scale_as_the_force_breakdown() {
    let (vehicle, _) = finned();
    let Some(r) = offscreen(&vehicle) else { return };
    let gpu = r.gpu;
    let families = [Family::Rudder, Family::DorsalFin];
    let mut lab = lab_at(ManeuverKind::Standard("turn"), 12.0, Some(&families));
    let camera = dorsal::cli::screenshot::camera(&lab);
    let mut capture = LabCapture::new(&gpu, &lab, (1280, 720));
    let (image, _) = capture.render(&gpu, &mut lab, &camera, 3);
    let rect = dorsal::ui::diagram_rect(capture.context()).expect("the diagram was drawn");
    // The breakdown at the playhead, laid out as the panel does.
    let run = &lab.session.main;
    let t = lab.session.time_s;
    let model = run.models().nearest(run.sample_at(t).fin_fraction);
    let forces = run.forces_at(t);
    let visible = Family::ALL.map(|f| families.contains(&f));
    let plan = plan_forces(model, &forces, &visible);
    let layout = PlanLayout::for_model(model, &plan, [rect.min.x, rect.min.y, rect.width(), rect.height()]);
    let near = |p: [f32; 2], c: [u8; 3]| {
        (-2..=2).any(|dy| {
            (-2..=2).any(|dx| {
                let q = image.pixel((p[0] as i32 + dx) as u32, (p[1] as i32 + dy) as u32);
                (0..3).all(|k| q[k].abs_diff(c[k]) < 45)
            })
        })
    };
    let mut lengths = Vec::new();
    for f in &plan {
        let (tail, head) = layout.arrow_px(f);
        let along = |s: f32| [tail[0] + s * (head[0] - tail[0]), tail[1] + s * (head[1] - tail[1])];
        let length = (head[0] - tail[0]).hypot(head[1] - tail[1]);
        assert!(length > 30.0, "{:?}: {length} px", f.family);
        let c = dorsal::style::family_color(f.family);
        for s in [0.5, 0.7, 0.9] {
            assert!(near(along(s), c), "{:?}: its colour at {s} of the arrow", f.family);
        }
        // Not drawn the other way, nor longer than its force.
        let mirrored = [tail[0] - 0.7 * (head[0] - tail[0]), tail[1] - 0.7 * (head[1] - tail[1])];
        assert!(!near(mirrored, c), "{:?}: nothing the other way", f.family);
        assert!(!near(along(1.3), c), "{:?}: nothing beyond its head", f.family);
        lengths.push((length, f.force_n[0].hypot(f.force_n[1])));
    }
    // One scale: pixel lengths compare as the forces do.
    let (a, b) = (lengths[0], lengths[1]);
    assert!(((a.0 / b.0) as f64 / (a.1 / b.1) - 1.0).abs() < 0.01, "{lengths:?}");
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

#[test]
fn the_whole_lab_renders_on_opengl_without_view_formats() {
    // A machine with no Vulkan driver: wgpu falls back to OpenGL (mesa's llvmpipe through EGL), whose textures have
    // no other views; `dorsal screenshot --panel` must still capture the lab (it once panicked: VIEW_FORMATS).
    let gpu = match Gpu::headless_on(wgpu::Backends::GL) {
        Ok(gpu) => gpu,
        Err(e) if std::env::var("DORSAL_REQUIRE_RENDER").as_deref() == Ok("1") => {
            panic!("DORSAL_REQUIRE_RENDER=1 but no OpenGL adapter: {e}")
        }
        Err(e) => {
            eprintln!("skipped: no OpenGL adapter ({e})");
            return;
        }
    };
    assert_eq!(gpu.adapter.get_info().backend, wgpu::Backend::Gl, "{}", gpu.describe());
    assert!(
        !dorsal::viewer::paint::supports_view_formats(&gpu),
        "{}",
        gpu.describe()
    );
    let mut lab = lab_at(ManeuverKind::Standard("zigzag"), 6.0, None);
    let camera = dorsal::cli::screenshot::camera(&lab);
    let (image, _) = LabCapture::new(&gpu, &lab, (960, 540)).render(&gpu, &mut lab, &camera, 3);
    // Panels (egui's dark grey) down the side and a scene in the middle: not one flat colour.
    let pixel = |x: usize, y: usize| &image.rgba[(y * 960 + x) * 4..(y * 960 + x) * 4 + 3];
    let distinct: std::collections::HashSet<&[u8]> = (0..540)
        .step_by(9)
        .flat_map(|y| (0..960).step_by(8).map(move |x| (x, y)))
        .map(|(x, y)| pixel(x, y))
        .collect();
    assert!(
        distinct.len() > 50,
        "the capture shows the lab, not a blank target: {} colours",
        distinct.len()
    );
}
