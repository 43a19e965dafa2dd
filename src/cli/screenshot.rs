//! `dorsal screenshot`: one offscreen frame of the viewer lab, as PNG (works on a CPU Vulkan driver): the 3-D
//! scene, or with `--panel` the whole window with its panels, at a simulated time of a maneuver.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;

use super::args::{check_rudder, finite, VehicleArgs};
use crate::lab::choice::ManeuverKind;
use crate::maneuvers::turn::TurnSpec;
use crate::maneuvers::Standard;
use crate::model::vehicle::exact_number;
use crate::output::AtomicOutput;
use crate::render::camera::OrbitCamera;
use crate::render::gpu::Gpu;
use crate::render::offscreen::Offscreen;
use crate::ui::settings::{GhostSetting, ViewerSettings};
use crate::viewer::lab::Lab;
use crate::viewer::paint::LabCapture;

/// Flags of `dorsal screenshot`.
#[derive(Debug, Clone, Args)]
pub struct ScreenshotArgs {
    /// The PNG to write.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// Rudder angle (deg) of the maneuver shown (a turn unless --maneuver says otherwise).
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_hyphen_values = true)]
    pub rudder: f64,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Image size, WIDTHxHEIGHT pixels.
    #[arg(long, value_name = "WxH", default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// The simulated time to render (s).
    #[arg(long, alias = "time", value_name = "S", default_value_t = 12.0, value_parser = finite, allow_hyphen_values = true)]
    pub at: f64,
    /// The maneuver: free-run, turn, zigzag, pullout, spiral, depth-change (with its default parameters and
    /// --rudder), or a maneuver or scenario file.
    #[arg(long, value_name = "NAME|FILE")]
    pub maneuver: Option<String>,
    /// Show the ghost: the same vehicle without its dorsal fin (a scenario's own ghost otherwise).
    #[arg(long)]
    pub ghost: bool,
    /// Render the whole window: the egui panels (controls, plots, timeline, free-body diagram, stability) too.
    #[arg(long)]
    pub panel: bool,
    /// With --panel: open the towing tank's window (its PMM test at the playhead) and identify the run so far.
    #[arg(long, requires = "panel")]
    pub tank: bool,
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

/// The lab these flags describe, its playhead at `--at`.
pub fn lab(args: &ScreenshotArgs) -> Result<Lab> {
    let vehicle = args.vehicle.vehicle()?;
    check_rudder("--rudder", args.rudder, &vehicle)?;
    if !(args.at > 0.0 && args.at <= 7200.0) {
        bail!("--at {}: allowed (0, 7200] s", args.at);
    }
    let mut settings = ViewerSettings::from_vehicle(&vehicle, args.rudder);
    settings.choice.set(Standard::Turn(TurnSpec {
        rudder_deg: args.rudder,
        duration_s: args.at.max(65.0),
        ..TurnSpec::default()
    }));
    settings.choice.rudder_deg = args.rudder;
    if args.ghost {
        settings.ghost = GhostSetting::WithoutFin;
    }
    let file = match args.maneuver.as_deref() {
        None => None,
        Some(name) => match ManeuverKind::from_key(name) {
            Some(kind) => {
                settings.choice.kind = kind;
                None
            }
            None if Path::new(name).is_file() => Some(PathBuf::from(name)),
            None => bail!(
                "--maneuver {name}: neither a maneuver ({}) nor a file",
                ManeuverKind::all()
                    .iter()
                    .map(|k| k.key())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
    };
    let mut lab = Lab::new(vehicle, args.vehicle.vehicle.clone(), settings).context("--maneuver")?;
    if let Some(path) = file {
        lab.open(&path)
            .with_context(|| format!("--maneuver {}", path.display()))?;
        if args.ghost && lab.session.ghost.is_none() {
            lab.settings.ghost = GhostSetting::WithoutFin;
            lab.apply(crate::ui::Actions {
                ghost_changed: true,
                ..Default::default()
            });
        }
    }
    lab.session.advance(args.at).context("--at")?;
    if args.tank {
        lab.settings.show_tank = true;
        lab.apply(crate::ui::Actions {
            identify_run: true,
            ..Default::default()
        });
    }
    if lab.session.time_s + 1e-9 < args.at {
        bail!(
            "--at {}: after the maneuver's end ({})",
            exact_number(args.at),
            lab.session.main.run().ending_line()
        );
    }
    lab.refresh_metrics();
    lab.sync_controls();
    Ok(lab)
}

/// A camera looking at the vehicle (and the ghost) from astern and above.
pub fn camera(lab: &Lab) -> OrbitCamera {
    let t = lab.session.time_s;
    let state = lab.session.state();
    let mut p = state.position_m;
    let mut distance: f32 = 4.0;
    if let Some(g) = &lab.session.ghost {
        let q = g.sample_at(t).state.position_m;
        p = (p + q) / 2.0;
        distance = distance.max(1.3 * (q - state.position_m).norm() as f32 + 3.0);
    }
    OrbitCamera {
        target_m: glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32),
        azimuth_rad: state.attitude_rad.z as f32 + 2.4,
        distance_m: distance,
        ..Default::default()
    }
}

/// Runs `dorsal screenshot`.
pub fn run(args: &ScreenshotArgs) -> Result<()> {
    let mut lab = lab(args)?;
    let out = AtomicOutput::reserve_named(&args.out, "--out")?;
    let gpu = Gpu::headless()?;
    let camera = camera(&lab);
    let describe = gpu.describe();
    let image = if args.panel {
        LabCapture::new(&gpu, &lab, args.size)
            .render(&gpu, &mut lab, &camera, 3)
            .0
    } else {
        let mut offscreen = Offscreen::new(gpu, args.size, &lab.session.main.vehicle().hull);
        offscreen.render(&lab.frame(&camera, args.size.0 as f32 / args.size.1 as f32))
    };
    out.write_all(&image.to_png())?;
    eprintln!(
        "wrote {} ({}×{}, {} at t = {:.2} s, {describe})",
        args.out.display(),
        args.size.0,
        args.size.1,
        lab.session.maneuver.name,
        lab.session.time_s
    );
    Ok(())
}
