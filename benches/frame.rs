//! Offscreen frame time of the viewer at 1280×720 (on whatever adapter the machine has; on CI machines the CPU
//! Vulkan driver): the 3-D scene alone, and the whole lab window (a zig-zag with the ghost, both trails, the force
//! arrows, the free-body diagram, the stability window, the plots and the panels), with its parts timed apart.
//! Medians go to docs/performance.md.

use criterion::{criterion_group, criterion_main, Criterion};
use dorsal::lab::choice::ManeuverKind;
use dorsal::maneuvers::turn::{run_turn, TurnSpec};
use dorsal::model::vehicle::{DorsalOverride, Vehicle};
use dorsal::render::camera::OrbitCamera;
use dorsal::render::frame::turn_end;
use dorsal::render::gpu::Gpu;
use dorsal::render::offscreen::Offscreen;
use dorsal::ui::settings::{GhostSetting, ViewerSettings};
use dorsal::viewer::lab::Lab;
use dorsal::viewer::paint::{layout, LabCapture};

fn vehicle() -> Vehicle {
    DorsalOverride {
        x_m: Some(0.15),
        angle_deg: Some(-10.0),
        ..Default::default()
    }
    .apply(&Vehicle::default_remus())
    .unwrap()
}

fn lab() -> Lab {
    let v = vehicle();
    let mut settings = ViewerSettings::from_vehicle(&v, 10.0);
    settings.choice.kind = ManeuverKind::Standard("zigzag");
    settings.ghost = GhostSetting::WithoutFin;
    let mut lab = Lab::new(v, "remus100-trakht2019".into(), settings).unwrap();
    lab.session.advance(8.0).unwrap();
    lab.refresh_metrics();
    lab
}

fn frame(c: &mut Criterion) {
    let Ok(gpu) = Gpu::headless() else {
        eprintln!("skipped: no graphics adapter");
        return;
    };
    eprintln!("adapter: {}", gpu.describe());
    let vehicle = vehicle();
    let simulator = dorsal::Simulator::new(vehicle.clone()).expect("the vehicle is valid");
    let model = simulator.model();
    let turn = run_turn(
        &simulator,
        &TurnSpec {
            rudder_deg: 10.0,
            duration_s: 30.0,
            ..Default::default()
        },
    )
    .unwrap();
    let p = turn.last().state.position_m;
    let camera = OrbitCamera {
        target_m: glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32),
        ..Default::default()
    };
    let mut group = c.benchmark_group("frame");
    group.sample_size(20);
    {
        let mut offscreen = Offscreen::new(Gpu::headless().unwrap(), (1280, 720), &vehicle.hull);
        group.bench_function("offscreen_frame_1280x720", |b| {
            b.iter(|| offscreen.render(&turn_end(model, &turn.run, &camera, 1280.0 / 720.0)))
        });
    }
    let mut lab = lab();
    let camera = dorsal::cli::screenshot::camera(&lab);
    let mut capture = LabCapture::new(&gpu, &lab, (1280, 720));
    group.bench_function("lab_frame_1280x720_ghost_panels_unchanged", |b| {
        b.iter(|| capture.paint(&gpu, &mut lab, &camera, false))
    });
    // Playing: the playhead moves a frame (1/60 s) each time, so the plots, the timeline, the free-body diagram and
    // the scene change, as in a window during a run (restarted at the end of the zig-zag).
    group.bench_function("lab_frame_1280x720_ghost_panels_playing", |b| {
        b.iter(|| {
            if lab.session.finished() {
                lab.session.seek(1.0);
            }
            lab.session.advance(1.0 / 60.0).unwrap();
            lab.refresh_metrics();
            lab.sync_controls();
            capture.paint(&gpu, &mut lab, &camera, false)
        })
    });
    group.bench_function("lab_frame_1280x720_panels_redrawn_whole", |b| {
        b.iter(|| capture.paint(&gpu, &mut lab, &camera, true))
    });
    group.bench_function("lab_frame_readback_1280x720", |b| b.iter(|| capture.read(&gpu)));
    group.bench_function("lab_scene_frame_build", |b| b.iter(|| lab.frame(&camera, 1.6)));
    let ctx = egui::Context::default();
    dorsal::ui::configure(&ctx);
    let raw = || egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 720.0))),
        ..Default::default()
    };
    for _ in 0..3 {
        layout(&ctx, raw(), &mut lab, (1280, 720));
    }
    group.bench_function("lab_ui_layout_and_tessellation", |b| {
        b.iter(|| layout(&ctx, raw(), &mut lab, (1280, 720)))
    });
    group.bench_function("stability_recompute", |b| {
        b.iter(|| dorsal::lab::session::StabilityPair::of(lab.session.main.vehicle()))
    });
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
