//! `dorsal depth-change`: a step of the depth autopilot's setpoint, 6-DOF.

use anyhow::{bail, Result};
use clap::Args;
use serde_json::Value;

use super::args::{finite, positive};
use super::maneuver::{run_one, LabelledRun, ManeuverFlags, Study};
use super::summary::Summary;
use crate::engine::program::{Maneuver, VehicleChoice, MAX_DURATION_S};
use crate::maneuvers::depth_change::{DepthChangeMetrics, DepthChangeSpec};
use crate::model::motion::Dof;
use crate::model::vehicle::{short_number, Vehicle};

/// Flags of `dorsal depth-change`.
#[derive(Debug, Clone, Args)]
pub struct DepthChangeArgs {
    /// Target depth (m, 0 to 11000; the hull must stay below the surface).
    #[arg(long, value_name = "M", value_parser = finite, allow_negative_numbers = true)]
    pub to: f64,
    /// Start depth (m; default the vehicle file's `environment.default_depth_m`).
    #[arg(long, value_name = "M", value_parser = finite, allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Simulated time (s, at most 7200).
    #[arg(long, value_name = "S", default_value_t = 120.0, value_parser = positive, allow_negative_numbers = true)]
    pub duration: f64,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

impl DepthChangeArgs {
    fn spec(&self) -> DepthChangeSpec {
        DepthChangeSpec {
            from_m: self.from.or(self.flags.depth),
            to_m: self.to,
            duration_s: self.duration,
            sample_rate_hz: self.flags.sample_rate,
        }
    }
}

impl Study for DepthChangeArgs {
    fn default_dof(&self) -> Dof {
        Dof::Six
    }

    fn primary(&self, vehicle: VehicleChoice) -> Maneuver {
        self.spec().maneuver(vehicle)
    }

    fn run(&self, vehicle: &Vehicle, flags: &ManeuverFlags) -> Result<Vec<LabelledRun>> {
        let mut maneuver = flags.apply(self.primary(flags.choice()));
        maneuver.initial.depth_m = self.spec().from_m;
        Ok(vec![run_one(vehicle, &maneuver, "depth_change")?])
    }

    fn metrics(&self, runs: &[LabelledRun]) -> Value {
        serde_json::to_value(DepthChangeMetrics::from_run(&runs[0].run, &self.spec())).expect("metrics serialise")
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &Value) -> String {
        let from = m.get("from_m").and_then(Value::as_f64).unwrap_or_default();
        let what = format!(
            "depth change {} → {} m by the depth autopilot",
            short_number(from),
            short_number(self.to)
        );
        let mut s = Summary::new(vehicle, &what, runs);
        let band = m.get("settle_band_m").and_then(Value::as_f64).unwrap_or_default();
        s.metric("rise time", m.get("rise_time_s"), "s", "10 % to 90 % of the change");
        s.metric(
            "settling time",
            m.get("settling_time_s"),
            "s",
            &format!("into ±{} m of the target for good", short_number(band)),
        );
        s.metric("depth overshoot", m.get("depth_overshoot_m"), "m", "beyond the target");
        s.metric("depth overshoot", m.get("depth_overshoot_pct"), "%", "of the change");
        s.metric("largest pitch", m.get("max_pitch_deg"), "deg", "largest |θ| on the way");
        s.metric(
            "pitch overshoot",
            m.get("pitch_overshoot_deg"),
            "deg",
            "|θ| beyond the depth loop's pitch-command limit",
        );
        s.metric("final depth", m.get("final_depth_m"), "m", "at the end");
        s.line("(the stern planes' history: --json, --csv)");
        s.events(runs);
        s.finish()
    }
}

/// Runs `dorsal depth-change`.
pub fn run(args: &DepthChangeArgs) -> Result<()> {
    let vehicle = args.flags.vehicle.vehicle()?;
    if args.flags.dof == Some(Dof::Three) {
        bail!("--dof 3: a depth change is a 6-DOF maneuver");
    }
    if args.flags.no_autopilot {
        bail!("--no-autopilot: a depth change is made by the depth autopilot");
    }
    let radius = 0.5 * vehicle.hull.diameter_m;
    for (flag, value) in [("--to", Some(args.to)), ("--from", args.from)] {
        if let Some(v) = value {
            if !(v > radius && v <= 11_000.0) {
                bail!("{flag} {v}: allowed ({radius}, 11000] m (the hull must stay below the surface)");
            }
        }
    }
    if args.duration > MAX_DURATION_S {
        bail!("--duration {}: at most {MAX_DURATION_S} s", args.duration);
    }
    super::maneuver::execute(args, &args.flags)
}
