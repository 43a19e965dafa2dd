//! Offscreen frame time of the viewer's scene at 1280×720 (on whatever adapter the machine has; on CI machines the
//! CPU Vulkan driver). Medians go to docs/performance.md.

use criterion::{criterion_group, criterion_main, Criterion};
use dorsal::maneuver::turn::{run_turn, TurnSpec};
use dorsal::model::motion::Model;
use dorsal::model::vehicle::{DorsalOverride, Vehicle};
use dorsal::render::camera::OrbitCamera;
use dorsal::render::frame::{build, ArrowOptions, FrameInput};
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
    let state = turn.last().state;
    let trail: Vec<[f64; 3]> = turn.samples.iter().map(|s| s.state.position_m.into()).collect();
    let forces = model.forces(&state, &turn.controls);
    let mut offscreen = Offscreen::new(gpu, (1280, 720), &vehicle.hull);
    let camera = OrbitCamera::default();
    let mut group = c.benchmark_group("frame");
    group.sample_size(20);
    group.bench_function("offscreen_frame_1280x720", |b| {
        b.iter(|| {
            let f = build(&FrameInput {
                model: &model,
                state: &state,
                controls: &turn.controls,
                dorsal_deploy: 1.0,
                forces: Some((
                    &forces,
                    ArrowOptions {
                        visible: [true; 10],
                        newtons_per_m: 10.0,
                    },
                )),
                trail: &trail,
                camera: &camera,
                aspect: 1280.0 / 720.0,
            });
            offscreen.render(&f)
        })
    });
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
