//! `dorsal uncertainty`: Monte Carlo over the vehicle's stated input distributions, the bands of a study's outputs,
//! bare and with the fin, and of the fin's gain on paired samples.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{anyhow, bail, Result};
use clap::Args;

use super::sensitivity::StudyFlags;
use crate::model::vehicle::{InputDistribution, Vehicle};
use crate::output::check_distinct;
use crate::studies::uncertainty::{
    distributions_from_toml, monte_carlo, vehicle_distributions, Band, UncertaintyReport, MAX_SAMPLES,
};

/// Flags of `dorsal uncertainty`.
#[derive(Debug, Clone, Args)]
pub struct UncertaintyArgs {
    #[command(flatten)]
    pub study: StudyFlags,
    /// Number of paired samples (1 to 100000).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub samples: usize,
    /// Seed of the random draws (0 to 2⁶⁴ − 1; the same seed gives the same result).
    #[arg(long, value_name = "S", default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// A TOML file whose `[uncertainty]` table replaces the vehicle file's.
    #[arg(long, value_name = "FILE")]
    pub uncertainty: Option<PathBuf>,
}

/// The distributions: the `--uncertainty` file's, checked against the vehicle, or the vehicle file's.
fn distributions(args: &UncertaintyArgs, vehicle: &Vehicle) -> Result<BTreeMap<String, InputDistribution>> {
    let Some(path) = &args.uncertainty else {
        return Ok(vehicle_distributions(vehicle)?);
    };
    let text = crate::input::read_text("--uncertainty", path)?;
    distributions_from_toml(&text, vehicle).map_err(|e| anyhow!("--uncertainty {}: {e}", path.display()))
}

/// Runs `dorsal uncertainty`.
pub fn run(args: &UncertaintyArgs) -> Result<()> {
    if !(1..=MAX_SAMPLES).contains(&args.samples) {
        bail!("--samples {}: allowed 1 to {MAX_SAMPLES}", args.samples);
    }
    let (bare, with_fin) = args.study.vehicles()?;
    let measured = args.study.measured(&bare)?;
    let spread = distributions(args, &bare)?;
    check_distinct(&[("--csv", args.study.csv.as_deref())])?;
    let csv = args
        .study
        .csv
        .as_deref()
        .map(|p| super::stdout::TextOutput::reserve(p, "--csv", args.study.json))
        .transpose()?;
    // One sample first times this machine: a long run says how long before it starts.
    let started = std::time::Instant::now();
    monte_carlo(measured.clone(), &bare, &with_fin, &spread, 1, args.seed).map_err(|e| anyhow!(e))?;
    let projected_s = started.elapsed().as_secs_f64() * args.samples as f64 / rayon::current_num_threads() as f64;
    if projected_s > 20.0 {
        eprintln!("uncertainty: {} samples, projected {projected_s:.0} s", args.samples);
    }
    let u =
        monte_carlo(measured.clone(), &bare, &with_fin, &spread, args.samples, args.seed).map_err(|e| anyhow!(e))?;
    let outputs = measured.outputs();
    let outputs = outputs.as_slice();
    let labels = ["bare", "with_fin", "fin_gain_pct"];
    if let Some(out) = csv {
        let mut text = String::from("output,configuration,nominal,p05,median,p95\n");
        for (k, o) in outputs.iter().enumerate() {
            for (c, label) in labels.iter().enumerate() {
                let b = u.bands[c][k];
                let nominal = match c {
                    0 | 1 => u.nominal[c][k],
                    _ => 100.0 * (u.nominal[1][k] / u.nominal[0][k] - 1.0),
                };
                text.push_str(&format!("{o},{label},{nominal},{},{},{}\n", b.p05, b.median, b.p95));
            }
        }
        out.write_all(&text)?;
    }
    let gain_nominal = u.nominal_gain_pct();
    if args.study.json {
        crate::cli::stdout::write_json(&UncertaintyReport::new(&u, &spread))?;
        return Ok(());
    }
    if args.study.csv.is_some() {
        return Ok(());
    }
    crate::outln!("{} — fin: {}", bare.name, with_fin.dorsal_fin.describe());
    crate::outln!(
        "{} paired samples (seed {}, {} failed) over {} uncertain inputs",
        u.samples,
        u.seed,
        u.failed,
        spread.len()
    );
    crate::outln!(
        "{:<22} {:<14} {:>12} {:>12} {:>12} {:>12}",
        "output",
        "",
        "nominal",
        "5 %",
        "median",
        "95 %"
    );
    for (k, o) in outputs.iter().enumerate() {
        for (c, label) in ["bare", "with fin", "fin gain (%)"].iter().enumerate() {
            let b: Band = u.bands[c][k];
            let nominal = if c < 2 { u.nominal[c][k] } else { gain_nominal[k] };
            crate::outln!(
                "{:<22} {label:<14} {nominal:>12.4} {:>12.4} {:>12.4} {:>12.4}",
                if c == 0 { o } else { &"" },
                b.p05,
                b.median,
                b.p95
            );
        }
    }
    Ok(())
}
