//! `dorsal coeffs`: every derived coefficient, with units and Prestero's published value.

use anyhow::Result;
use clap::Args;

use super::args::VehicleArgs;
use crate::model::motion::Model;
use crate::model::table::{coefficient_table, CoefficientValues};

/// Flags of `dorsal coeffs`.
#[derive(Debug, Clone, Args)]
pub struct CoeffsArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Print one JSON object (SI units, angles in rad) instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs `dorsal coeffs`.
pub fn run(args: &CoeffsArgs) -> Result<()> {
    let vehicle = args.vehicle.vehicle()?;
    let model = Model::new(&vehicle)?;
    if args.json {
        crate::cli::stdout::write_json(&CoefficientValues::of(&model, &vehicle))?;
        return Ok(());
    }
    let table = coefficient_table(&model);
    crate::outln!("{}", vehicle.name);
    crate::outln!("dorsal fin: {}", vehicle.dorsal_fin.describe());
    let o = &vehicle.model;
    crate::outln!(
        "model readings: first-moment sign {:?}, Munk added mass {:?}, convective added mass {:?}, Xu̇ {:?}, fin tip {:?}, \
         fin inflow {:?}, roll-drag radius {:?}",
        o.first_moment_sign,
        o.munk_added_mass,
        o.convective_added_mass,
        o.axial_added_mass,
        o.fin_tip_height,
        o.fin_inflow_speed,
        o.roll_drag_radius
    );
    crate::outln!();
    crate::outln!(
        "{:<18} {:>14} {:<12} {:>12}  {:<10}  description",
        "coefficient",
        "value",
        "unit",
        "Prestero",
        "origin"
    );
    for e in &table {
        let published = e.prestero.map_or(String::from("—"), |p| format!("{p:.4}"));
        let origin = if vehicle.coefficients.contains_key(e.key) {
            "overridden"
        } else {
            "derived"
        };
        crate::outln!(
            "{:<18} {:>14.5} {:<12} {:>12}  {:<10}  {}",
            e.key,
            e.value,
            e.unit,
            published,
            origin,
            e.description
        );
    }
    Ok(())
}
