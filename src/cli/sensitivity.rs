//! `dorsal sensitivity`: the elasticity of a study's outputs to every vehicle-file input and every derived
//! coefficient, bare and with the fin, the most influential first.

use std::path::PathBuf;

use anyhow::{anyhow, bail, Result};
use clap::builder::PossibleValuesParser;
use clap::Args;

use super::args::{finite, flag_of_keyword, positive, VehicleArgs};
use crate::maneuvers::Standard;
use crate::model::vehicle::Vehicle;
use crate::output::check_distinct;
use crate::studies::sensitivity::{
    sensitivity, study_vehicles, Elasticities, Measured, SensitivityReport, StudyError, MAX_STEP_PCT,
};

/// The values of `--maneuver`: the catalogue's studied maneuvers (a 3-DOF turn: steady yaw rate, radius, drift,
/// surge; a 3-DOF zig-zag δ/δ: first and second overshoot) and `stability` (the straight run's slow eigenvalue and
/// criterion C).
fn study_keys() -> PossibleValuesParser {
    PossibleValuesParser::new(Standard::studied_keys().into_iter().chain(["stability"]))
}

/// The flags `sensitivity` and `uncertainty` share.
#[derive(Debug, Clone, Args)]
pub struct StudyFlags {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// What is measured.
    #[arg(long, default_value = "turn", value_parser = study_keys())]
    pub maneuver: String,
    /// Rudder angle of the turn or zig-zag (deg, within the vehicle's limit; not 0).
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_hyphen_values = true)]
    pub rudder: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write a CSV here (`-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

impl StudyFlags {
    /// The bare vehicle and the same vehicle with its fin erected (the fin flags applied).
    pub fn vehicles(&self) -> Result<(Vehicle, Vehicle)> {
        if self.vehicle.no_dorsal {
            bail!("--no-dorsal: the study compares the bare vehicle with the fin; give the fin's flags instead");
        }
        Ok(study_vehicles(&self.vehicle.vehicle()?))
    }

    /// The measured study, its rudder checked.
    pub fn measured(&self, vehicle: &Vehicle) -> Result<Measured> {
        Measured::checked(&self.maneuver, self.rudder, vehicle)
            .map_err(|e| anyhow!("{} {}: {}", flag_of_keyword(e.field), e.value, e.reason))
    }
}

/// Flags of `dorsal sensitivity`.
#[derive(Debug, Clone, Args)]
pub struct SensitivityArgs {
    #[command(flatten)]
    pub study: StudyFlags,
    /// The relative step of the central differences (%, in (0, 20]).
    #[arg(long, value_name = "PCT", default_value_t = 1.0, value_parser = positive, allow_hyphen_values = true)]
    pub step: f64,
}

/// Runs `dorsal sensitivity`.
pub fn run(args: &SensitivityArgs) -> Result<()> {
    if args.step > MAX_STEP_PCT {
        bail!("--step {}: allowed (0, {MAX_STEP_PCT}] %", args.step);
    }
    let (bare, with_fin) = args.study.vehicles()?;
    let measured = args.study.measured(&bare)?;
    check_distinct(&[("--csv", args.study.csv.as_deref())])?;
    let csv = args
        .study
        .csv
        .as_deref()
        .map(|p| super::stdout::TextOutput::reserve(p, "--csv", args.study.json))
        .transpose()?;
    let step = args.step / 100.0;
    let s = sensitivity(measured.clone(), &bare, &with_fin, step).map_err(|e| anyhow!(e))?;
    let outputs = measured.outputs();
    let outputs = outputs.as_slice();
    if let Some(out) = csv {
        let mut text = String::from("name,kind,value,configuration");
        for o in outputs {
            text.push_str(&format!(",{o}"));
        }
        text.push('\n');
        for row in &s.inputs {
            for (label, r) in [("bare", &row.bare), ("with_fin", &row.with_fin)] {
                text.push_str(
                    &format!("{},{:?},{},{label}", row.input.name, row.input.kind, row.input.value).to_lowercase(),
                );
                match r {
                    Ok(e) => e.central.iter().for_each(|v| text.push_str(&format!(",{v}"))),
                    Err(_) => outputs.iter().for_each(|_| text.push(',')),
                }
                text.push('\n');
            }
        }
        out.write_all(&text)?;
    }
    if args.study.json {
        crate::cli::stdout::write_json(&SensitivityReport::new(&s, args.step))?;
        return Ok(());
    }
    if args.study.csv.is_some() {
        return Ok(());
    }
    crate::outln!("{} — fin: {}", bare.name, with_fin.dorsal_fin.describe());
    crate::outln!(
        "elasticity (∂y/∂p)·(p/y) by ±{} % central differences, bare | with the fin",
        args.step
    );
    crate::out!("{:<44}", "input");
    for o in outputs {
        crate::out!(" {o:>22}");
    }
    crate::outln!();
    for row in s.inputs.iter().filter(|r| r.largest() >= 1e-3) {
        crate::out!("{:<44}", row.input.name);
        for i in 0..outputs.len() {
            let cell = |r: &Result<Elasticities, StudyError>| {
                r.as_ref().map_or("—".to_string(), |e| format!("{:+.3}", e.central[i]))
            };
            crate::out!(" {:>22}", format!("{} | {}", cell(&row.bare), cell(&row.with_fin)));
        }
        crate::outln!();
    }
    let quiet = s.inputs.iter().filter(|r| r.largest() < 1e-3).count();
    crate::outln!(
        "({quiet} inputs with |e| < 0.001 not shown; {} inputs at 0 not perturbed; --json lists all)",
        s.skipped_zero.len()
    );
    Ok(())
}
