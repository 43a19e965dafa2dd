//! `dorsal fmu`: packs the vehicle of the flags as an FMI 3.0 co-simulation FMU (`docs/fmu.md`): the shared library
//! `dorsal_fmu` built beside this executable (`cargo build --release`), its `modelDescription.xml` written from
//! the vehicle's variables, and the vehicle itself in `resources/`.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;
use dorsal_fmu::description::model_description;
use dorsal_fmu::instance::{Exported, MODEL_IDENTIFIER};

use super::args::{parse_dof, VehicleArgs};
use crate::model::motion::Dof;
use crate::output::AtomicOutput;

/// Flags of `dorsal fmu`.
#[derive(Debug, Clone, Args)]
pub struct FmuArgs {
    /// The FMU to write (.fmu).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The vehicle and its fins, as every maneuver takes them; the dorsal fin's x, area, span and sweep stay
    /// parameters of the FMU.
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Degrees of freedom: 3 (the horizontal plane) or 6.
    #[arg(long, value_name = "3|6", default_value = "3", value_parser = parse_dof)]
    dof: Dof,
    /// The FMU's shared library to pack (default: $DORSAL_FMU_LIBRARY, else the `libdorsal_fmu.so` that Cargo
    /// built beside this executable or in its `deps/`).
    #[arg(long, value_name = "FILE")]
    library: Option<PathBuf>,
}

/// The FMI platform tuple of this build (`x86_64-linux`, `aarch64-darwin`, `x86_64-windows`).
fn platform() -> String {
    let os = match std::env::consts::OS {
        "macos" => "darwin",
        other => other,
    };
    format!("{}-{os}", std::env::consts::ARCH)
}

/// The shared library's file name on this platform (`libdorsal_fmu.so`).
fn library_file_name() -> String {
    format!(
        "{}{MODEL_IDENTIFIER}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// The shared library to pack: `--library`, else $DORSAL_FMU_LIBRARY, else the one beside this executable.
fn find_library(given: Option<&Path>) -> Result<PathBuf> {
    if let Some(path) = given {
        if !path.is_file() {
            bail!("--library {}: no such file", path.display());
        }
        return Ok(path.to_path_buf());
    }
    if let Some(path) = std::env::var_os("DORSAL_FMU_LIBRARY") {
        let path = PathBuf::from(path);
        if !path.is_file() {
            bail!("DORSAL_FMU_LIBRARY={}: no such file", path.display());
        }
        return Ok(path);
    }
    let exe = std::env::current_exe().context("cannot locate the dorsal executable")?;
    // Cargo puts the library beside the executable when it builds the FMU's crate itself, and in `deps/` when it
    // builds it as the command line's dependency: the newer of the two.
    let beside = exe.with_file_name(library_file_name());
    let in_deps = exe.with_file_name("deps").join(library_file_name());
    let modified = |p: &PathBuf| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    if let Some(newest) = [beside, in_deps]
        .into_iter()
        .filter(|p| p.is_file())
        .max_by_key(|p| modified(p))
    {
        return Ok(newest);
    }
    bail!(
        "the FMU's shared library {} is not built beside {}: run `cargo build --release -p dorsal-fmu` (or give \
         --library FILE)",
        library_file_name(),
        exe.display()
    )
}

/// Runs `dorsal fmu`.
pub fn run(args: &FmuArgs) -> Result<()> {
    crate::output::refuse_stdout("--out", Some(&args.out))?;
    // The inputs first (noted, so that `--out` may not replace one), then the output reserved before the work.
    let vehicle = args.vehicle.vehicle()?;
    let library = find_library(args.library.as_deref())?;
    let binary = std::fs::read(&library).with_context(|| format!("cannot read {}", library.display()))?;
    crate::input::note("--library", &library);
    let out = AtomicOutput::reserve(&args.out, "--out")?;
    let exported = Exported::new(vehicle, args.dof).map_err(|e| anyhow::anyhow!("{e}"))?;
    let description = model_description(&exported, None);

    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let mut add = |name: &str, bytes: &[u8]| -> Result<()> {
        zip.start_file(name, options)?;
        zip.write_all(bytes)?;
        Ok(())
    };
    add("modelDescription.xml", description.as_bytes())?;
    let shared = format!(
        "binaries/{}/{MODEL_IDENTIFIER}{}",
        platform(),
        std::env::consts::DLL_SUFFIX
    );
    add(&shared, &binary)?;
    for (name, text) in exported.resources() {
        add(&format!("resources/{name}"), text.as_bytes())?;
    }
    let bytes = zip.finish()?.into_inner();
    out.write_all(&bytes)?;
    eprintln!(
        "wrote {} ({} variables, {}-DOF, {} kB)",
        args.out.display(),
        exported.variables.len(),
        if args.dof == Dof::Six { 6 } else { 3 },
        bytes.len() / 1000
    );
    Ok(())
}
