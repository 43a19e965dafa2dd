//! `dorsal view`: the interactive 3D viewer lab.

use anyhow::{bail, Result};
use clap::Args;

use super::args::parse_dof;
use super::args::{check_rudder, finite, VehicleArgs};
use super::screenshot::parse_size;
use crate::lab::choice::ManeuverKind;
use crate::model::motion::Dof;
use crate::ui::settings::ViewerSettings;
use crate::viewer::lab::Lab;
use crate::viewer::{self, Script};

/// Flags of `dorsal view`.
#[derive(Debug, Clone, Args)]
pub struct ViewArgs {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Initial rudder angle (deg).
    #[arg(long, value_name = "DEG", default_value_t = 0.0, value_parser = finite, allow_hyphen_values = true)]
    pub rudder: f64,
    /// Degrees of freedom: 3 or 6.
    #[arg(long, value_name = "3|6", default_value = "3", value_parser = parse_dof)]
    pub dof: Dof,
    /// Window size, WIDTHxHEIGHT pixels.
    #[arg(long, value_name = "WxH", default_value = "1600x900", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Scripted check: set the rudder to this angle (deg) through the UI state at --script-at, close at --exit-after,
    /// and print what was seen as JSON.
    #[arg(long, value_name = "DEG", value_parser = finite, allow_hyphen_values = true, requires = "exit_after")]
    pub script_rudder: Option<f64>,
    /// Simulated time of the scripted rudder change (s).
    #[arg(long, value_name = "S", default_value_t = 2.0, value_parser = finite)]
    pub script_at: f64,
    /// Scripted check: pick this maneuver at the start (free-run, turn, zigzag, pullout, spiral, depth-change).
    #[arg(long, value_name = "NAME", requires = "exit_after")]
    pub script_maneuver: Option<String>,
    /// Scripted check: turn the ghost (the vehicle without its fin) on at this simulated time (s).
    #[arg(long, value_name = "S", value_parser = finite, requires = "exit_after")]
    pub script_ghost_at: Option<f64>,
    /// Close the window after this much simulated time (s).
    #[arg(long, value_name = "S", value_parser = finite)]
    pub exit_after: Option<f64>,
}

/// Runs `dorsal view`.
pub fn run(args: &ViewArgs) -> Result<()> {
    let vehicle = args.vehicle.vehicle()?;
    check_rudder("--rudder", args.rudder, &vehicle)?;
    if let Some(r) = args.script_rudder {
        check_rudder("--script-rudder", r, &vehicle)?;
    }
    let maneuver = match args.script_maneuver.as_deref() {
        None => None,
        Some(name) => Some(ManeuverKind::from_key(name).ok_or_else(|| {
            anyhow::anyhow!(
                "--script-maneuver {name}: not one of {}",
                ManeuverKind::all()
                    .iter()
                    .map(|k| k.key())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })?),
    };
    let script = match args.exit_after {
        Some(t) if t <= 0.0 => bail!("--exit-after {t}: must be greater than 0"),
        Some(t) => Some(Script {
            maneuver,
            rudder_at_s: args.script_at,
            rudder_deg: args.script_rudder,
            ghost_at_s: args.script_ghost_at,
            exit_after_s: t,
        }),
        None => None,
    };
    let mut settings = ViewerSettings::from_vehicle(&vehicle, args.rudder);
    settings.choice.six_dof = args.dof == Dof::Six;
    let lab = Lab::new(vehicle, args.vehicle.vehicle.clone(), settings)?;
    viewer::run(lab, args.size, script)
}
