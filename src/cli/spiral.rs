//! `dorsal spiral`: Dieudonné's direct spiral (both branches) and, with `--reverse`, Bech's reverse spiral.

use anyhow::{bail, Result};
use clap::Args;
use serde_json::{json, Value};

use super::args::{check_rudder, positive, range_number};
use super::maneuver::{run_one, LabelledRun, ManeuverFlags, Study};
use super::summary::Summary;
use crate::engine::program::{Maneuver, VehicleChoice, MAX_DURATION_S};
use crate::maneuvers::spiral::{loop_width_deg, SpiralPoint, SpiralSpec};
use crate::model::motion::Dof;
use crate::model::vehicle::{exact_number, short_number, Vehicle};

/// Flags of `dorsal spiral`.
#[derive(Debug, Clone, Args)]
pub struct SpiralArgs {
    /// The first branch's rudder angles, START:STOP:STEP (deg; STEP > 0 walks from START towards STOP) or a list.
    #[arg(
        long,
        value_name = "START:STOP:STEP",
        default_value = "25:-25:2.5",
        allow_hyphen_values = true
    )]
    pub rudder: String,
    /// How long each angle is held (s; the direct spiral holds 2 × angles − 1 of them, down and back up, at most
    /// 7200 s in all).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    pub hold: f64,
    /// Also run Bech's reverse spiral over the yaw rates the direct spiral reached.
    #[arg(long)]
    pub reverse: bool,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

/// Most rudder angles a spiral's branch may hold.
const MAX_SPIRAL_ANGLES: usize = 1000;

/// Parses a spiral's rudder sequence: `START:STOP:STEP` in either direction, or a comma list; at least 2 angles.
pub fn parse_sequence(text: &str) -> Result<Vec<f64>> {
    let flag = "--rudder";
    let number = |s: &str| range_number(flag, text, s);
    let values: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            bail!("{flag} {text}: a range is START:STOP:STEP");
        }
        let (start, stop, step) = (number(parts[0])?, number(parts[1])?, number(parts[2])?);
        if step.is_nan() || step <= 0.0 {
            bail!("{flag} {text}: STEP must be greater than 0");
        }
        let count = ((stop - start).abs() / step + 1e-9).floor();
        if count + 1.0 > MAX_SPIRAL_ANGLES as f64 {
            bail!("{flag} {text}: {} angles, at most {MAX_SPIRAL_ANGLES}", count + 1.0);
        }
        let direction = (stop - start).signum();
        (0..=count as usize)
            .map(|i| ((start + direction * i as f64 * step) * 1e12).round() / 1e12)
            .collect()
    } else {
        text.split(',').map(number).collect::<Result<_>>()?
    };
    if values.len() < 2 {
        bail!("{flag} {text}: a spiral needs at least two rudder angles (the range is empty or a single angle)");
    }
    Ok(values)
}

impl SpiralArgs {
    fn spec(&self) -> Result<SpiralSpec> {
        Ok(SpiralSpec {
            rudder_deg: parse_sequence(&self.rudder)?,
            hold_s: self.hold,
            dof: self.flags.dof.unwrap_or(Dof::Three),
            sample_rate_hz: self.flags.sample_rate,
        })
    }

    /// The yaw rates the reverse spiral holds: as many as the direct branch has angles, over the range it reached.
    fn reverse_rates(spec: &SpiralSpec, direct: &[SpiralPoint]) -> Vec<f64> {
        let (lo, hi) = direct.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.yaw_rate_deg_s), b.max(p.yaw_rate_deg_s))
        });
        let n = spec.rudder_deg.len();
        (0..n).map(|i| hi - (hi - lo) * i as f64 / (n - 1) as f64).collect()
    }
}

impl Study for SpiralArgs {
    fn duration_flag(&self) -> &'static str {
        "--hold × the held angles"
    }

    fn primary(&self, vehicle: VehicleChoice) -> Maneuver {
        self.spec().expect("checked before").direct(vehicle)
    }

    fn run(&self, vehicle: &Vehicle, flags: &ManeuverFlags) -> Result<Vec<LabelledRun>> {
        let spec = self.spec()?;
        let direct = run_one(vehicle, &flags.apply(spec.direct(flags.choice())), "direct")?;
        let mut runs = vec![direct];
        if self.reverse {
            let rates = Self::reverse_rates(&spec, &spec.direct_points(&runs[0].run));
            runs.push(run_one(
                vehicle,
                &flags.apply(spec.reverse(flags.choice(), &rates)),
                "reverse",
            )?);
        }
        Ok(runs)
    }

    fn metrics(&self, runs: &[LabelledRun]) -> Value {
        let spec = self.spec().expect("checked before");
        let mut points = spec.direct_points(&runs[0].run);
        let width = loop_width_deg(&points);
        if let Some(reverse) = runs.get(1) {
            let rates = Self::reverse_rates(&spec, &points);
            points.extend(spec.reverse_points(&reverse.run, &rates));
        }
        json!({ "points": points, "loop_width_deg": width, "stable": width == 0.0 })
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &Value) -> String {
        let spec = self.spec().expect("checked before");
        let what = format!(
            "{} spiral over {} rudder angles held {} s each",
            if self.reverse { "direct and reverse" } else { "direct" },
            spec.rudder_deg.len(),
            short_number(self.hold)
        );
        let mut s = Summary::new(vehicle, &what, runs);
        s.line(&format!("{:<8} {:>10} {:>14}", "branch", "rudder", "yaw rate"));
        for p in m.get("points").and_then(Value::as_array).into_iter().flatten() {
            let (branch, rudder, rate) = (p.get("branch"), p.get("rudder_deg"), p.get("yaw_rate_deg_s"));
            s.line(&format!(
                "{:<8} {:>8.2} ° {:>9.3} deg/s",
                branch.and_then(Value::as_str).unwrap_or("?"),
                rudder.and_then(Value::as_f64).unwrap_or(f64::NAN),
                rate.and_then(Value::as_f64).unwrap_or(f64::NAN)
            ));
        }
        s.metric(
            "loop width",
            m.get("loop_width_deg"),
            "deg",
            "rudder range of the hysteresis loop (0: none)",
        );
        s.metric(
            "stable",
            m.get("stable"),
            "",
            "no loop: straight-line stable (Dieudonné)",
        );
        s.events(runs);
        s.finish()
    }
}

/// Runs `dorsal spiral`.
pub fn run(args: &SpiralArgs) -> Result<()> {
    let vehicle = args.flags.vehicle.vehicle()?;
    let spec = args.spec()?;
    for &d in &spec.rudder_deg {
        check_rudder("--rudder", d, &vehicle)?;
    }
    // The direct spiral is the longest run (the reverse one holds each of its yaw rates once).
    let held = spec.sequence().len();
    let total = args.hold * held as f64;
    if total > MAX_DURATION_S {
        bail!(
            "--hold {} s × {held} held angles ({} down, {} back up) = {} s: at most {MAX_DURATION_S} s",
            exact_number(args.hold),
            spec.rudder_deg.len(),
            held - spec.rudder_deg.len(),
            short_number(total)
        );
    }
    super::maneuver::execute(args, &args.flags)
}
