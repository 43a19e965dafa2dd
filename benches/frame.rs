//! Offscreen frame time of the viewer's scene at 1280×720 (on whatever adapter the machine has; on CI machines the
//! CPU Vulkan driver). Medians go to docs/performance.md.

use criterion::{criterion_group, criterion_main, Criterion};
use dorsal::maneuver::turn::{run_turn, TurnSpec};
use dorsal::model::motion::Model;
use dorsal::model::vehicle::{DorsalOverride, Vehicle};
use dorsal::render::camera::OrbitCamera;
use dorsal::render::frame::turn_end;
use dorsal::render::gpu::Gpu;
use dorsal::render::offscreen::Offscreen;

fn frame(c: &mut Criterion) {
    let Ok(gpu) = Gpu::headless() else {
        eprintln!("skipped: no graphics adapter");
        return;
    };
    eprintln!("adapter: {}", gpu.describe());
    let vehicle = DorsalOverride {
        x_m: Some(0.15),
        angle_deg: Some(-10.0),
        ..Default::default()
    }
    .apply(&Vehicle::default_remus())
    .unwrap();
    let model = Model::new(&vehicle);
    let turn = run_turn(
        &model,
        &TurnSpec {
            rudder_deg: 10.0,
            duration_s: 30.0,
            ..Default::default()
        },
    )
    .unwrap();
    let mut offscreen = Offscreen::new(gpu, (1280, 720), &vehicle.hull);
    let p = turn.last().state.position_m;
    let camera = OrbitCamera {
        target_m: glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32),
        ..Default::default()
    };
    let mut group = c.benchmark_group("frame");
    group.sample_size(20);
    group.bench_function("offscreen_frame_1280x720", |b| {
        b.iter(|| offscreen.render(&turn_end(&model, &turn, &camera, 1280.0 / 720.0)))
    });
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
