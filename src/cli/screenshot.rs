//! `dorsal screenshot`: one offscreen frame of the viewer's scene, as PNG (works on a CPU Vulkan driver).

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use super::args::{check_rudder, finite, VehicleArgs};
use crate::maneuver::turn::{run_turn, TurnSpec};
use crate::model::motion::Model;
use crate::output::AtomicOutput;
use crate::render::camera::OrbitCamera;
use crate::render::frame::turn_end;
use crate::render::gpu::Gpu;
use crate::render::offscreen::Offscreen;

/// Flags of `dorsal screenshot`.
#[derive(Debug, Clone, Args)]
pub struct ScreenshotArgs {
    /// The PNG to write.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// Rudder angle (deg) of the turn shown.
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_negative_numbers = true)]
    pub rudder: f64,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Image size, WIDTHxHEIGHT pixels.
    #[arg(long, value_name = "WxH", default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Simulated time before the frame (s).
    #[arg(long, value_name = "S", default_value_t = 12.0, value_parser = finite)]
    pub time: f64,
}

/// Parses `WIDTHxHEIGHT`.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{text}`: expected WIDTHxHEIGHT"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| format!("`{text}`: `{s}` is not a whole number"))
    };
    let (w, h) = (parse(w)?, parse(h)?);
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err(format!("`{text}`: each side must be 16…8192 pixels"));
    }
    Ok((w, h))
}

/// Runs `dorsal screenshot`.
pub fn run(args: &ScreenshotArgs) -> Result<()> {
    let vehicle = args.vehicle.vehicle()?;
    check_rudder("--rudder", args.rudder, &vehicle)?;
    if args.time <= 0.0 || args.time > 600.0 {
        bail!("--time {}: allowed (0, 600] s", args.time);
    }
    let out = AtomicOutput::reserve_named(&args.out, "--out")?;
    let model = Model::new(&vehicle);
    let turn = run_turn(
        &model,
        &TurnSpec {
            rudder_deg: args.rudder,
            duration_s: args.time,
            sample_interval_s: 0.05,
            ..Default::default()
        },
    )?;
    let gpu = Gpu::headless()?;
    let mut offscreen = Offscreen::new(gpu, args.size, &vehicle.hull);
    let state = turn.last().state;
    let p = state.position_m;
    let camera = OrbitCamera {
        target_m: glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32),
        azimuth_rad: state.attitude_rad.z as f32 + 2.4,
        ..Default::default()
    };
    let frame = turn_end(&model, &turn, &camera, args.size.0 as f32 / args.size.1 as f32);
    let image = offscreen.render(&frame);
    out.write_all(&image.to_png())?;
    eprintln!(
        "wrote {} ({}×{}, {})",
        args.out.display(),
        args.size.0,
        args.size.1,
        offscreen.gpu.describe()
    );
    Ok(())
}
