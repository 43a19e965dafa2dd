//! `dorsal pullout`: Bech's pull-out from a starboard turn and from the mirrored port turn.

use anyhow::{bail, Result};
use clap::Args;
use serde_json::Value;

use super::args::{check_rudder, finite, positive};
use super::maneuver::{run_one, LabelledRun, ManeuverFlags, Study};
use super::summary::Summary;
use crate::analysis::stability::HorizontalStability;
use crate::engine::program::{Maneuver, VehicleChoice, MAX_DURATION_S};
use crate::maneuvers::pullout::{PulloutMetrics, PulloutSpec};
use crate::model::motion::Dof;
use crate::model::vehicle::{short_number, Vehicle};

/// Flags of `dorsal pullout`.
#[derive(Debug, Clone, Args)]
pub struct PulloutArgs {
    /// Rudder angle of the turn (deg, within the vehicle's limit, not 0).
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_negative_numbers = true)]
    pub rudder: f64,
    /// Length of the turn before the rudder returns to 0 (s).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    pub turn_duration: f64,
    /// Time simulated after the release (s, at least 10; turn + after at most 7200).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    pub after: f64,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

impl PulloutArgs {
    fn spec(&self) -> PulloutSpec {
        PulloutSpec {
            rudder_deg: self.rudder.abs(),
            turn_duration_s: self.turn_duration,
            after_s: self.after,
            dof: self.flags.dof.unwrap_or(Dof::Three),
            sample_rate_hz: self.flags.sample_rate,
        }
    }
}

fn side_json(run: &LabelledRun, spec: &PulloutSpec) -> Value {
    serde_json::to_value(PulloutMetrics::from_run(&run.run, spec)).expect("metrics serialise")
}

impl Study for PulloutArgs {
    fn duration_flag(&self) -> &'static str {
        "--turn-duration + --after"
    }

    fn primary(&self, vehicle: VehicleChoice) -> Maneuver {
        self.spec().maneuver(vehicle)
    }

    fn run(&self, vehicle: &Vehicle, flags: &ManeuverFlags) -> Result<Vec<LabelledRun>> {
        let spec = self.spec();
        let starboard = flags.apply(spec.maneuver(flags.choice()));
        let port = flags.apply(spec.mirrored().maneuver(flags.choice()));
        Ok(vec![
            run_one(vehicle, &starboard, "starboard")?,
            run_one(vehicle, &port, "port")?,
        ])
    }

    fn metrics(&self, runs: &[LabelledRun]) -> Value {
        let spec = self.spec();
        let mut top = side_json(&runs[0], &spec);
        let port = side_json(&runs[1], &spec.mirrored());
        let map = top.as_object_mut().expect("an object");
        map.insert("port".into(), port);
        // What the linear model predicts for the decay: the slow sway–yaw eigenvalue's time constant.
        let model = runs[0].models.nearest(runs[0].run.last().fin_fraction);
        // (null where the fin's angle leaves no straight-run trim within the rudder's limits).
        let linear = HorizontalStability::of_straight_run(model).ok();
        map.insert(
            "linear_time_constant_s".into(),
            Value::from(linear.map(|l| l.slow_time_constant_s())),
        );
        top
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &Value) -> String {
        let what = format!(
            "pull-out after a {} s turn at rudder ±{}°, {} s after the release",
            short_number(self.turn_duration),
            short_number(self.rudder.abs()),
            short_number(self.after)
        );
        let mut s = Summary::new(vehicle, &what, runs);
        for (side, v) in [("starboard turn", Some(m)), ("port turn", m.get("port"))] {
            let Some(v) = v else { continue };
            s.line(&format!("{side}:"));
            s.metric(
                "steady yaw rate",
                v.get("yaw_rate_steady_deg_s"),
                "deg/s",
                "in the turn, before the release",
            );
            s.metric(
                "yaw rate after 10 s",
                v.get("yaw_rate_after_10s_deg_s"),
                "deg/s",
                "10 s after the release",
            );
            s.metric(
                "residual yaw rate",
                v.get("residual_yaw_rate_deg_s"),
                "deg/s",
                "at the end (0: stable straight)",
            );
            s.metric(
                "decay time constant",
                v.get("decay_time_constant_s"),
                "s",
                "of the yaw rate's decay (fit)",
            );
            s.metric("stable", v.get("stable"), "", "the yaw rate decays to 0 (Bech)");
        }
        s.metric(
            "linear time constant",
            m.get("linear_time_constant_s"),
            "s",
            "of the slow sway–yaw mode",
        );
        s.events(runs);
        s.finish()
    }
}

/// Runs `dorsal pullout`.
pub fn run(args: &PulloutArgs) -> Result<()> {
    let vehicle = args.flags.vehicle.vehicle()?;
    if args.rudder == 0.0 {
        bail!("--rudder 0: a pull-out needs a turn");
    }
    check_rudder("--rudder", args.rudder, &vehicle)?;
    if args.after < 10.0 {
        bail!(
            "--after {}: at least 10 s (the yaw rate 10 s after the release is reported)",
            args.after
        );
    }
    if args.turn_duration + args.after > MAX_DURATION_S {
        bail!(
            "--turn-duration + --after = {} s: at most {MAX_DURATION_S} s",
            args.turn_duration + args.after
        );
    }
    super::maneuver::execute(args, &args.flags)
}
