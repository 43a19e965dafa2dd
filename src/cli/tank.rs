//! `dorsal tank TEST`: a captive-model test in the virtual towing tank (static drift, rudder, fin angle, pitch and
//! stern planes, the rotating arm, the PMM's pure sway, yaw, heave and pitch): the derivatives it measures beside
//! the model's own (`crate::tank`), as text or `--json`, its readings as `--csv` (the SIMMAN channels) and `--rrd`;
//! and `dorsal tank waves`, the vehicle held in a regular wave: the amplitudes of its wave loads
//! (`crate::tank::waves`), its readings as `--csv`.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{anyhow, Result};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::Args;

use super::args::{positive, VehicleArgs};
use crate::model::motion::Model;
use crate::model::vehicle::exact_number;
use crate::output::check_distinct;
use crate::tank::dynamometer::Convention;
use crate::tank::waves::{run_wave_tank, WaveTankError, WaveTankReport, WaveTankSpec, WAVE_CHANNELS};
use crate::tank::{run_tank, TankError, TankReport, TankSpec, TankTest, READING_CHANNELS};

/// What `dorsal tank` runs: a captive test of the model's derivatives, or the vehicle held in a wave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankChoice {
    /// A captive test on the carriage.
    Captive(TankTest),
    /// The wave test.
    Waves,
}

/// The wave test's key and description.
const WAVES: (&str, &str) = (
    "waves",
    "the vehicle held at --depth heading north in a regular wave: the amplitudes of its Froude–Krylov and \
     diffraction loads",
);

/// The tests, each with its description, as clap's possible values (the core's list and the wave test).
fn test_parser() -> impl clap::builder::TypedValueParser<Value = TankChoice> {
    let values = TankTest::ALL
        .map(|t| PossibleValue::new(t.key()).help(t.description()))
        .into_iter()
        .chain(std::iter::once(PossibleValue::new(WAVES.0).help(WAVES.1)));
    PossibleValuesParser::new(values).map(|key| match TankTest::from_key(&key) {
        Some(test) => TankChoice::Captive(test),
        None => TankChoice::Waves,
    })
}

/// The conventions as clap's possible values.
fn convention_parser() -> impl clap::builder::TypedValueParser<Value = Convention> {
    let values = Convention::ALL.map(|c| PossibleValue::new(c.key()).help(c.description()));
    PossibleValuesParser::new(values).map(|key| {
        Convention::ALL
            .into_iter()
            .find(|c| c.key() == key)
            .expect("a listed convention")
    })
}

/// Flags of `dorsal tank`.
#[derive(Debug, Clone, Args)]
pub struct TankArgs {
    /// The test.
    #[arg(value_parser = test_parser())]
    pub test: TankChoice,
    /// The vehicle and its dorsal fin.
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Carriage speed (m/s, in [0.1, 10]); default the vehicle's steady speed.
    #[arg(long, value_name = "M_S", value_parser = positive)]
    pub speed: Option<f64>,
    /// What the readings include.
    #[arg(long, value_parser = convention_parser(), default_value = "hydrodynamic")]
    pub convention: Convention,
    /// Static tests: the half-range swept (deg, at most 20; r′ = rL/U for the rotating arm, at most 1); default 2°
    /// (drift, pitch), 3° (rudder, fin, stern planes), r′ 0.05.
    #[arg(long, value_name = "DEG|R'", value_parser = positive)]
    pub range: Option<f64>,
    /// Static tests: the number of conditions across the range.
    #[arg(long, value_name = "N", default_value_t = 21)]
    pub points: usize,
    /// PMM: the path's amplitude (m): sway or heave, or the lateral (vertical) excursion of yaw (pitch); default
    /// 0.01 m.
    #[arg(long, value_name = "M", value_parser = positive)]
    pub amplitude: Option<f64>,
    /// PMM: the frequency (Hz, at most 10); default 0.025 Hz (sway, heave), ω′ = ωL/U = 1 (yaw, pitch).
    #[arg(long, value_name = "HZ", value_parser = positive)]
    pub frequency: Option<f64>,
    /// Rotating arm: a drift angle held on the arm (deg, + to starboard, at most 20° either way): Y_r, N_r at that
    /// drift and the cross terms Y_r_abs_v, N_r_abs_v (their change per |v|).
    #[arg(long, value_name = "DEG", value_parser = super::args::finite, allow_hyphen_values = true)]
    pub drift: Option<f64>,
    /// PMM: whole cycles analysed.
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub cycles: usize,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the readings here (`-`: standard output): time, the swept condition, the loads X Y Z K M N, the
    /// position and attitude, the body velocities and accelerations.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Record the readings (the loads and the motion as series, the derivatives as a document) to this `.rrd`.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Waves: the wave's height, crest to trough (m, 0 for still water; at most 1/7 of its length); default 1 m.
    #[arg(long, value_name = "M", value_parser = super::args::finite, allow_hyphen_values = true)]
    pub height: Option<f64>,
    /// Waves: the wave's period (s); default 6 s.
    #[arg(long, value_name = "S", value_parser = super::args::finite, allow_hyphen_values = true)]
    pub period: Option<f64>,
    /// Waves: the direction the wave travels toward (deg, clockwise from north; the vehicle heads north: 180 is
    /// head seas, 90 beam seas); default 180.
    #[arg(long, value_name = "DEG", value_parser = super::args::finite, allow_hyphen_values = true)]
    pub direction: Option<f64>,
    /// Waves: the depth of the vehicle's centre of buoyancy (m); default 2 m.
    #[arg(long, value_name = "M", value_parser = super::args::finite, allow_hyphen_values = true)]
    pub depth: Option<f64>,
    /// Waves: the water's depth (m; default deep water).
    #[arg(long, value_name = "M", value_parser = positive)]
    pub water_depth: Option<f64>,
    /// Waves: hold an exact prolate spheroid of semi-axes A,B (m) instead of the vehicle, with Lamb's added mass
    /// (the reference's check body is 0.8077,0.0959).
    #[arg(long, value_name = "A,B", value_parser = parse_semi_axes, allow_hyphen_values = true)]
    pub spheroid: Option<[f64; 2]>,
}

/// Parses `--spheroid A,B`: two numbers (checked as a spheroid by the wave test).
fn parse_semi_axes(text: &str) -> std::result::Result<[f64; 2], String> {
    let parts: Vec<&str> = text.split(',').collect();
    let numbers: Vec<f64> = parts.iter().filter_map(|p| p.trim().parse::<f64>().ok()).collect();
    match numbers[..] {
        [a, b] if parts.len() == 2 => Ok([a, b]),
        _ => Err(format!("`{text}`: expected A,B, the semi-axes (m), e.g. 0.8077,0.0959")),
    }
}

/// The flag that sets a field of [`TankSpec`].
fn flag_of(field: &str) -> &'static str {
    match field {
        "speed_m_s" => "--speed",
        "range" => "--range",
        "points" => "--points",
        "amplitude_m" => "--amplitude",
        "frequency_hz" => "--frequency",
        "cycles" => "--cycles",
        "drift_deg" => "--drift",
        "dorsal" => "--no-dorsal",
        _ => "--vehicle",
    }
}

/// Runs `dorsal tank`.
pub fn run(args: &TankArgs) -> Result<()> {
    let test = match args.test {
        TankChoice::Waves => return run_waves(args),
        TankChoice::Captive(test) => test,
    };
    let waves_only = [
        ("--height", args.height.is_some()),
        ("--period", args.period.is_some()),
        ("--direction", args.direction.is_some()),
        ("--depth", args.depth.is_some()),
        ("--water-depth", args.water_depth.is_some()),
        ("--spheroid", args.spheroid.is_some()),
    ];
    if let Some(flag) = first_given(&waves_only) {
        return Err(anyhow!(
            "{flag}: a setting of the waves test (`dorsal tank waves`), not of {}",
            test.key()
        ));
    }
    check_distinct(&[("--csv", args.csv.as_deref()), ("--rrd", args.rrd.as_deref())])?;
    let vehicle = args.vehicle.vehicle()?;
    let model = Model::new(&vehicle)?;
    let spec = TankSpec {
        test,
        speed_m_s: args.speed,
        convention: args.convention,
        range: args.range,
        points: args.points,
        amplitude_m: args.amplitude,
        frequency_hz: args.frequency,
        cycles: args.cycles,
        drift_deg: args.drift,
        ..TankSpec::new(test)
    };
    let report = run_tank(&model, &spec).map_err(|e| match e {
        TankError::Setting {
            field: "dorsal",
            value,
            reason,
        } => anyhow!(
            "{}: the dorsal fin is {value}; {reason} (give --dorsal-angle, --dorsal-x or --dorsal-area, or a \
             vehicle with it erected)",
            test.key()
        ),
        TankError::Setting { field, value, reason } => anyhow!("{} {value}: {reason}", flag_of(field)),
        TankError::Trim(t) => anyhow!("the carriage's straight run: {t}"),
        e @ TankError::NotFinite { .. } => anyhow!("{e} (--amplitude, --frequency)"),
    })?;
    let rrd = args
        .rrd
        .as_deref()
        .map(|p| crate::output::AtomicOutput::reserve(p, "--rrd"))
        .transpose()?;
    if let Some(out) = rrd {
        crate::record::file::save_tank(out, &report)?;
    }
    let csv = || csv_text(&READING_CHANNELS, report.readings.iter().map(|r| r.channels()));
    write_outputs(args, csv, &report, || summary(&report))
}

/// The first of `flags` given, if any.
fn first_given(flags: &[(&'static str, bool)]) -> Option<&'static str> {
    flags.iter().find(|(_, given)| *given).map(|(flag, _)| *flag)
}

/// Writes a test's readings to `--csv` (`csv`), then, unless the CSV went to standard output, its `report` as
/// `--json` or its text `summary`.
fn write_outputs(
    args: &TankArgs,
    csv: impl FnOnce() -> String,
    report: &impl serde::Serialize,
    summary: impl FnOnce() -> String,
) -> Result<()> {
    let out = args
        .csv
        .as_deref()
        .map(|p| super::stdout::TextOutput::reserve(p, "--csv", args.json))
        .transpose()?;
    let csv_to_stdout = matches!(out, Some(super::stdout::TextOutput::Stdout));
    if let Some(out) = out {
        out.write_all(&csv())?;
    }
    if csv_to_stdout {
        return Ok(());
    }
    if args.json {
        super::stdout::write_json(report)
    } else {
        super::stdout::write_text(&summary())
    }
}

/// Runs `dorsal tank waves`: the wave test's amplitudes as text or `--json`, its readings as `--csv`.
fn run_waves(args: &TankArgs) -> Result<()> {
    let captive_only = [
        ("--speed", args.speed.is_some()),
        ("--range", args.range.is_some()),
        ("--amplitude", args.amplitude.is_some()),
        ("--frequency", args.frequency.is_some()),
        ("--drift", args.drift.is_some()),
        ("--rrd", args.rrd.is_some()),
    ];
    if let Some(flag) = first_given(&captive_only) {
        return Err(anyhow!(
            "{flag}: not a setting of the waves test (the vehicle is held at rest)"
        ));
    }
    let vehicle = args.vehicle.vehicle()?;
    let model = Model::new(&vehicle)?;
    let default = WaveTankSpec::default();
    let spec = WaveTankSpec {
        height_m: args.height.unwrap_or(default.height_m),
        period_s: args.period.unwrap_or(default.period_s),
        direction_deg: args.direction.unwrap_or(default.direction_deg),
        depth_m: args.depth.unwrap_or(default.depth_m),
        water_depth_m: args.water_depth,
        spheroid_m: args.spheroid,
    };
    let report = run_wave_tank(&model, &spec).map_err(|e| match e {
        WaveTankError::Sea(w) => {
            let flag = match w.field {
                "height_m" => "--height",
                "period_s" => "--period",
                "direction_deg" => "--direction",
                "water_depth_m" => "--water-depth",
                other => other,
            };
            anyhow!("{flag} {}: {}", w.value, w.reason)
        }
        WaveTankError::Depth { value, reason } => anyhow!("--depth {value}: {reason}"),
        WaveTankError::Seabed { value, reason } => anyhow!("--water-depth {value}: {reason}"),
        WaveTankError::Spheroid { value, reason } => anyhow!("--spheroid {value}: {reason}"),
    })?;
    let csv = || csv_text(&WAVE_CHANNELS, report.readings.iter().map(|r| r.channels()));
    write_outputs(args, csv, &report, || waves_summary(&report))
}

/// The wave test's text summary.
fn waves_summary(r: &WaveTankReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "waves: H = {} m, T = {} s toward {}°, the vehicle held at {} m heading north",
        exact_number(r.height_m),
        exact_number(r.period_s),
        exact_number(r.direction_deg),
        exact_number(r.depth_m)
    );
    let _ = writeln!(
        s,
        "  k = {:.4} rad/m, λ = {:.2} m{}",
        r.wavenumber_rad_m,
        r.wavelength_m,
        r.water_depth_m.map_or(" (deep water)".to_string(), |h| format!(
            " in {} m of water",
            exact_number(h)
        ))
    );
    for (what, value, unit) in [
        ("heave, Froude–Krylov", r.froude_krylov_heave_n, "N"),
        ("heave, diffraction", r.diffraction_heave_n, "N"),
        ("heave, both", r.heave_force_amplitude_n, "N"),
        ("surge", r.surge_force_amplitude_n, "N"),
        ("sway", r.sway_force_amplitude_n, "N"),
        ("pitch moment", r.pitch_moment_amplitude_nm, "N·m"),
        ("yaw moment", r.yaw_moment_amplitude_nm, "N·m"),
    ] {
        let _ = writeln!(s, "  {what:<22} {value:>10.3} {unit} (amplitude)");
    }
    s
}

/// Readings as CSV: the `channels`' names, then one row per reading (angles in deg).
fn csv_text<R: AsRef<[f64]>>(channels: &[&str], rows: impl Iterator<Item = R>) -> String {
    let mut text = format!("{}\n", channels.join(","));
    for r in rows {
        let row: Vec<String> = r.as_ref().iter().map(|v| format!("{v:.9e}")).collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    text
}

/// The text summary: the test, the carriage and each derivative beside the model's.
fn summary(report: &TankReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} at U = {:.4} m/s (fin {}), {} convention",
        report.test,
        report.speed_m_s,
        if report.dorsal_deployed { "erected" } else { "retracted" },
        report.convention
    );
    if let Some(range) = report.range {
        let _ = writeln!(s, "  swept ±{range} ({} conditions)", report.readings.len());
    }
    if let (Some(a), Some(f), Some(w)) = (report.amplitude_m, report.frequency_hz, report.frequency_prime) {
        let _ = writeln!(
            s,
            "  amplitude {a} m, {f:.4} Hz (ω′ = {w:.3}), {} readings",
            report.readings.len()
        );
    }
    let _ = writeln!(
        s,
        "  {:<12} {:>14} {:>12} {:>14} {:>10}",
        "derivative", "measured", "std error", "model", "error"
    );
    for (name, d) in &report.derivatives {
        let _ = writeln!(
            s,
            "  {name:<12} {:>14.6} {:>12.2e} {:>14.6} {:>9.4}%",
            d.value, d.std_error, d.model, d.error_pct
        );
    }
    let _ = writeln!(s, "  residual rms {:.3e}", report.residual_rms);
    s
}
