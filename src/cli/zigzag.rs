//! `dorsal zigzag`: the zig-zag Z δ/ψs, horizontal (3-DOF by default) or vertical (6-DOF).

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};

use super::args::{check_rudder, finite, positive};
use super::maneuver::{run_one, LabelledRun, ManeuverFlags, Study};
use super::summary::Summary;
use crate::analysis::stability::HorizontalStability;
use crate::engine::program::{Maneuver, VehicleChoice, MAX_DURATION_S};
use crate::maneuvers::zigzag::{nomoto_fit, Plane, ZigzagMetrics, ZigzagSpec};
use crate::model::motion::Dof;
use crate::model::vehicle::{exact_number, short_number, Vehicle};

/// The plane of a zig-zag, as a flag value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlaneArg {
    /// Rudder, switching on the heading change.
    Horizontal,
    /// Stern planes, switching on the pitch (6-DOF).
    Vertical,
}

/// Flags of `dorsal zigzag`.
#[derive(Debug, Clone, Args)]
pub struct ZigzagArgs {
    /// Rudder (or stern-plane) angle δ (deg, within the vehicle's limit, not 0); its sign picks the first side.
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_negative_numbers = true)]
    pub rudder: f64,
    /// Switching heading change (or pitch) ψs (deg, in (0, 180); in (0, 60] for the vertical plane).
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_negative_numbers = true)]
    pub switch: f64,
    /// Plane of the zig-zag.
    #[arg(long, value_enum, default_value = "horizontal")]
    pub plane: PlaneArg,
    /// Number of switches (1 to 100).
    #[arg(long, value_name = "N", default_value_t = 4, allow_negative_numbers = true)]
    pub switches: usize,
    /// Run this long (s, at most 7200) instead of stopping at the check of yaw after the last switch.
    #[arg(long, value_name = "S", value_parser = positive, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

impl ZigzagArgs {
    fn spec(&self) -> ZigzagSpec {
        let plane = match self.plane {
            PlaneArg::Horizontal => Plane::Horizontal,
            PlaneArg::Vertical => Plane::Vertical,
        };
        ZigzagSpec {
            rudder_deg: self.rudder,
            switch_deg: self.switch,
            plane,
            switches: self.switches,
            dof: self
                .flags
                .dof
                .unwrap_or(if plane == Plane::Vertical { Dof::Six } else { Dof::Three }),
            duration_s: self.duration,
            sample_rate_hz: self.flags.sample_rate,
        }
    }
}

/// The JSON of a zig-zag's metrics (keys of the issue; pitch-plane names for the vertical zig-zag).
pub fn zigzag_json(m: &ZigzagMetrics, plane: Plane) -> Value {
    let mut v = json!({
        "overshoot_deg": m.overshoot_deg,
        "switch_times_s": m.switch_times_s,
        "initial_turning_time_s": m.initial_turning_time_s,
        "time_to_check_s": m.time_to_check_s,
        "period_s": m.period_s,
    });
    let map = v.as_object_mut().expect("an object");
    match plane {
        Plane::Horizontal => {
            map.insert("max_yaw_rate_deg_s".into(), json!(m.max_rate_deg_s));
        }
        Plane::Vertical => {
            map.insert("max_pitch_rate_deg_s".into(), json!(m.max_rate_deg_s));
            map.insert("depth_overshoot_m".into(), json!(m.depth_overshoot_m));
        }
    }
    v
}

impl Study for ZigzagArgs {
    fn default_dof(&self) -> Dof {
        self.spec().dof
    }

    fn primary(&self, vehicle: VehicleChoice) -> Maneuver {
        self.spec().maneuver(vehicle)
    }

    fn run(&self, vehicle: &Vehicle, flags: &ManeuverFlags) -> Result<Vec<LabelledRun>> {
        let maneuver = flags.apply(self.primary(flags.choice()));
        Ok(vec![run_one(vehicle, &maneuver, "zigzag")?])
    }

    fn metrics(&self, runs: &[LabelledRun]) -> Value {
        let spec = self.spec();
        let mut v = zigzag_json(&ZigzagMetrics::from_run(&runs[0].run, &spec), spec.plane);
        if spec.plane == Plane::Horizontal {
            // Nomoto K, T fitted to this zig-zag beside the linear model's (reference §4): their gap is how far the
            // maneuver is from the linear range.
            let map = v.as_object_mut().expect("an object");
            let fit = nomoto_fit(&runs[0].run);
            map.insert(
                "nomoto_fit".into(),
                fit.map_or(Value::Null, |(k, t)| json!({"K_per_s": k, "T_s": t})),
            );
            let model = runs[0].models.nearest(runs[0].run.last().fin_fraction);
            let linear = HorizontalStability::of_straight_run(model).ok();
            map.insert(
                "nomoto_linear".into(),
                linear.map_or(
                    Value::Null,
                    |l| json!({"K_per_s": l.nomoto_k_per_s, "T_s": l.nomoto_t_s()}),
                ),
            );
        }
        v
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &Value) -> String {
        let vertical = self.plane == PlaneArg::Vertical;
        let (plane, angle, switch, rate) = if vertical {
            ("vertical zig-zag, stern planes", "pitch", "θs", "max_pitch_rate_deg_s")
        } else {
            ("zig-zag, rudder", "heading change", "ψs", "max_yaw_rate_deg_s")
        };
        let what = format!(
            "{plane} ±{}° switching at ±{}° of {angle}, {} switches",
            short_number(self.rudder.abs()),
            short_number(self.switch),
            self.switches
        );
        let mut s = Summary::new(vehicle, &what, runs);
        s.metric(
            "overshoots",
            m.get("overshoot_deg"),
            "deg",
            &format!("{angle} beyond ±{switch} after each switch"),
        );
        if vertical {
            s.metric(
                "depth excursions",
                m.get("depth_overshoot_m"),
                "m",
                "largest depth change after each switch",
            );
        }
        s.metric(
            "switch times",
            m.get("switch_times_s"),
            "s",
            &format!("when the {angle} reached ±{switch}"),
        );
        s.metric(
            "initial turning time",
            m.get("initial_turning_time_s"),
            "s",
            "from the execute to the first switch",
        );
        s.metric(
            "times to check",
            m.get("time_to_check_s"),
            "s",
            &format!("each switch to the {angle} extreme after it"),
        );
        s.metric(
            "period",
            m.get("period_s"),
            "s",
            "one whole cycle (first to third switch)",
        );
        s.metric(
            "largest rate",
            m.get(rate),
            "deg/s",
            if vertical { "largest |q|" } else { "largest |r|" },
        );
        for (key, how) in [
            ("nomoto_fit", "fitted to this response"),
            ("nomoto_linear", "of the linear model"),
        ] {
            if let Some(n) = m.get(key) {
                s.metric(
                    "Nomoto K",
                    n.get("K_per_s"),
                    "1/s",
                    &format!("steady yaw rate per rudder angle, {how}"),
                );
                s.metric("Nomoto T", n.get("T_s"), "s", &format!("time constant, {how}"));
            }
        }
        s.events(runs);
        s.finish()
    }
}

/// Runs `dorsal zigzag`.
pub fn run(args: &ZigzagArgs) -> Result<()> {
    let vehicle = args.flags.vehicle.vehicle()?;
    if args.rudder == 0.0 {
        bail!("--rudder 0: a zig-zag needs a rudder angle");
    }
    check_rudder("--rudder", args.rudder, &vehicle)?;
    // A heading change switches below a half turn; a pitch at most at 60° (the vertical plane's own bound).
    let (allowed, ok) = if args.plane == PlaneArg::Vertical {
        ("(0, 60]", args.switch > 0.0 && args.switch <= 60.0)
    } else {
        ("(0, 180)", args.switch > 0.0 && args.switch < 180.0)
    };
    if !ok {
        bail!("--switch {}: allowed {allowed} deg", exact_number(args.switch));
    }
    if !(1..=100).contains(&args.switches) {
        bail!("--switches {}: allowed 1 to 100", args.switches);
    }
    if args.duration.is_some_and(|d| d > MAX_DURATION_S) {
        bail!(
            "--duration {}: at most {MAX_DURATION_S} s",
            exact_number(args.duration.unwrap_or_default())
        );
    }
    if args.plane == PlaneArg::Vertical && args.flags.dof == Some(Dof::Three) {
        bail!("--plane vertical needs --dof 6");
    }
    super::maneuver::execute(args, &args.flags)
}
