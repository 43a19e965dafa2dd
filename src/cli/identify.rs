//! `dorsal identify FILE.csv`: identification from a free-running trial (`crate::ident`): Nomoto 1 or 2, or the
//! linear sway–yaw (heave–pitch) model, by equation error refined by output error, with bootstrap intervals, the
//! parameters' correlation and condition number, and a validation score on a second trial; text or `--json`.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{anyhow, Context, Result};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::Args;

use crate::ident::record::{ColumnMap, Record};
use crate::ident::structure::ModelKind;
use crate::ident::{identify, IdentError, IdentSpec, Identification};
use crate::maneuvers::zigzag::Plane;

/// The models as clap's possible values (the core's list).
fn model_parser() -> impl TypedValueParser<Value = ModelKind> {
    let values = ModelKind::ALL.map(|m| PossibleValue::new(m.key()).help(m.description()));
    PossibleValuesParser::new(values).map(|key| ModelKind::from_key(&key).expect("a listed model"))
}

/// `horizontal` or `vertical`.
pub fn plane_parser() -> impl TypedValueParser<Value = Plane> {
    PossibleValuesParser::new([
        PossibleValue::new("horizontal").help("the rudder, sway and yaw"),
        PossibleValue::new("vertical").help("the stern planes, heave and pitch (6-DOF records)"),
    ])
    .map(|key| {
        if key == "vertical" {
            Plane::Vertical
        } else {
            Plane::Horizontal
        }
    })
}

/// Flags of `dorsal identify`.
#[derive(Debug, Clone, Args)]
pub struct IdentifyArgs {
    /// The trial's record (CSV with a header line): `dorsal run --csv`'s columns, or any mapped by --column.
    #[arg(value_name = "FILE.csv")]
    pub file: PathBuf,
    /// The model to identify.
    #[arg(long, value_parser = model_parser())]
    pub model: ModelKind,
    /// The plane (vertical: the linear heave–pitch model, from w, q, pitch and stern_plane).
    #[arg(long, value_parser = plane_parser(), default_value = "horizontal")]
    pub plane: Plane,
    /// Where a channel is: KEY=COLUMN[:deg|rad], KEY one of time, u, v, r, heading, rudder, w, q, pitch, depth,
    /// stern_plane (an angle's unit defaults to its column's suffix, _deg or _rad); repeatable.
    #[arg(long = "column", value_name = "KEY=COLUMN")]
    pub columns: Vec<String>,
    /// Score the identified model on a second trial (its NRMSE of r and ψ, or of w, q and θ).
    #[arg(long, value_name = "FILE.csv")]
    pub validate: Option<PathBuf>,
    /// Bootstrap replicates for the intervals (0: none; at most 10000).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub bootstrap: usize,
    /// The bootstrap's seed.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// The intervals' confidence level, in (0, 1).
    #[arg(long, value_name = "P", default_value_t = 0.95, value_parser = super::args::positive)]
    pub confidence: f64,
    /// The smoothing window's half-width (s) of the equation error's derivatives and the initial state.
    #[arg(long, value_name = "S", default_value_t = 0.5, value_parser = super::args::positive)]
    pub smoothing: f64,
    /// Add Gaussian noise to every channel (and the --validate record's) before identifying: a standard deviation of
    /// this fraction of the channel's own (in [0, 1]; a study of the estimate's spread).
    #[arg(long, value_name = "FRACTION", value_parser = super::args::finite)]
    pub noise: Option<f64>,
    /// The noise's seed.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub noise_seed: u64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// The flag that sets a field of [`IdentSpec`].
fn flag_of(field: &str) -> &'static str {
    match field {
        "replicates" => "--bootstrap",
        "confidence" => "--confidence",
        "smoothing_s" => "--smoothing",
        "plane" => "--plane",
        _ => "--model",
    }
}

/// Runs `dorsal identify`.
pub fn run(args: &IdentifyArgs) -> Result<()> {
    let spec = IdentSpec {
        replicates: args.bootstrap,
        seed: args.seed,
        confidence: args.confidence,
        smoothing_s: args.smoothing,
        ..IdentSpec::new(args.model, args.plane)
    };
    if let Some(noise) = args.noise {
        if !(0.0..=1.0).contains(&noise) {
            return Err(anyhow!("--noise {noise}: a fraction in [0, 1]"));
        }
    }
    let mut columns = ColumnMap::default();
    for mapping in &args.columns {
        columns.set(mapping)?;
    }
    let read = |path: &std::path::Path, name: &str, seed: u64| -> Result<Record> {
        let text = crate::input::read_record(name, path)?;
        let record = Record::from_csv(&text, &columns, &spec.needed_channels(), &spec.optional_channels())
            .with_context(|| format!("{name} {}", path.display()))?;
        Ok(match args.noise {
            Some(fraction) if fraction > 0.0 => record.with_noise(fraction, seed),
            _ => record,
        })
    };
    let record = read(&args.file, "FILE", args.noise_seed)?;
    let validation = args
        .validate
        .as_deref()
        .map(|p| read(p, "--validate", args.noise_seed.wrapping_add(1)))
        .transpose()?;
    let explain = |e: IdentError, name: &str, file: &std::path::Path| match e {
        IdentError::Setting { field, value, reason } => anyhow!("{} {value}: {reason}", flag_of(field)),
        e => anyhow!("{name} {}: {e}", file.display()),
    };
    let mut identification = identify(&record, &spec).map_err(|e| explain(e, "FILE", &args.file))?;
    if let (Some(record), Some(path)) = (validation, args.validate.as_deref()) {
        identification
            .validate(&record, &spec)
            .map_err(|e| explain(e, "--validate", path))?;
    }
    if args.json {
        super::stdout::write_json(&identification)
    } else {
        super::stdout::write_text(&summary(&identification))
    }
}

/// The text summary.
fn summary(id: &Identification) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} model ({} plane) from {} samples over {:.1} s at {:.4} Hz{}",
        id.model,
        if id.plane == Plane::Vertical {
            "vertical"
        } else {
            "horizontal"
        },
        id.samples,
        id.duration_s,
        id.sample_rate_hz,
        id.speed_m_s.map_or(String::new(), |u| format!(", u = {u:.4} m/s"))
    );
    let interval = |i: Option<[f64; 2]>| i.map_or(String::new(), |[lo, hi]| format!("  [{lo:.6}, {hi:.6}]"));
    let intervals = id.intervals.as_ref();
    for (k, [re, im]) in id.derived.eigenvalues.iter().enumerate() {
        let i = intervals.map(|i| i.eigenvalues_interval[k][0]);
        let _ = writeln!(s, "  eigenvalue {}: {re:.6} {im:+.6}i 1/s{}", k + 1, interval(i));
    }
    let interval_of = intervals.map(|i| i.nomoto());
    for (k, (name, value)) in id.derived.nomoto().into_iter().enumerate() {
        let i = interval_of.and_then(|i| i[k]);
        if let Some(v) = value {
            let _ = writeln!(s, "  Nomoto {name:<8} {v:.6}{}", interval(i));
        }
    }
    let _ = writeln!(s, "  parameters (states {}; input {}):", id.states.join(", "), id.input);
    for (k, name) in id.parameters.names.iter().enumerate() {
        let i = id.parameters.interval.as_ref().map(|i| i[k]);
        let i = i.map_or(String::new(), |[lo, hi]| format!("  [{lo:.4e}, {hi:.4e}]"));
        let _ = writeln!(s, "    {name:<10} {:>12.4e}{i}", id.parameters.value[k]);
    }
    let _ = writeln!(
        s,
        "  condition number {:.3e} (equation error's regressors {:.3e})",
        id.condition_number, id.equation_error.condition_number
    );
    let scores = |score: &crate::ident::Score| -> String {
        let parts: Vec<String> = score
            .nrmse
            .iter()
            .map(|(k, v)| format!("{k} {:.3}%", 100.0 * v))
            .collect();
        parts.join(", ")
    };
    let _ = writeln!(s, "  fit NRMSE: {}", scores(&id.fit.score));
    if let Some(v) = &id.validation {
        let _ = writeln!(s, "  validation NRMSE: {}", scores(v));
    }
    if let Some(b) = &id.bootstrap {
        let _ = writeln!(
            s,
            "  intervals: {:.0}% of {} bootstrap replicates (blocks of {:.2} s, seed {}{})",
            100.0 * b.confidence,
            b.replicates,
            b.block_length_s,
            b.seed,
            if b.failed > 0 {
                format!(", {} failed", b.failed)
            } else {
                String::new()
            }
        );
    }
    let _ = writeln!(s, "  note: {}", id.identifiable);
    s
}
