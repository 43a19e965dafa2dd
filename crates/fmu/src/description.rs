//! The FMU's `modelDescription.xml` (FMI 3.0, co-simulation): written from the same variable list the shared
//! library serves, so that the two cannot disagree (the instantiation token is their digest).

use std::fmt::Write as _;

use dorsal_core::Dof;

use crate::instance::{Exported, MODEL_IDENTIFIER};
use crate::variables::{Causality, Kind, UNITS};

/// `text` with XML's five special characters escaped, for an attribute's value.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// A number as the description writes it: the shortest text that reads back as the same value.
fn number(v: f64) -> String {
    format!("{v:?}")
}

/// The model description of `exported`; `generated_at` is the `generationDateAndTime` (ISO 8601, UTC), left out
/// where `None` (so that the same export gives the same file).
pub fn model_description(exported: &Exported, generated_at: Option<&str>) -> String {
    let v = &exported.vehicle;
    let dof = if exported.dof == Dof::Six { 6 } else { 3 };
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = write!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{}" description="{}" author="dorsal" version="{}" generationTool="dorsal {}" variableNamingConvention="flat""#,
        escape(&format!("{} ({dof}-DOF)", v.name)),
        exported.token(),
        escape(&format!(
            "The {} AUV (Trakht 2019, Prestero 2001), {dof}-DOF, dorsal fin: {}; its coefficients derived from its geometry",
            v.name,
            v.dorsal_fin.describe()
        )),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
    if let Some(at) = generated_at {
        let _ = write!(x, r#" generationDateAndTime="{}""#, escape(at));
    }
    x += ">\n";
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesIntermediateUpdate="false"/>"#
    );
    x += "  <UnitDefinitions>\n";
    for (name, [kg, m, s, rad], factor) in UNITS {
        let mut base = String::new();
        for (key, exp) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if exp != 0 {
                let _ = write!(base, r#" {key}="{exp}""#);
            }
        }
        if factor != 1.0 {
            let _ = write!(base, r#" factor="{}""#, number(factor));
        }
        let _ = writeln!(x, r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#, escape(name));
    }
    x += "  </UnitDefinitions>\n";
    x += "  <LogCategories>\n";
    for (name, what) in [
        (
            "logStatusError",
            "errors: a variable out of range, a call in the wrong state, a run that failed",
        ),
        ("logEvents", "the run ended by itself (a broach, the seabed)"),
    ] {
        let _ = writeln!(x, r#"    <Category name="{name}" description="{}"/>"#, escape(what));
    }
    x += "  </LogCategories>\n";
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="65" tolerance="{}" stepSize="0.1"/>"#,
        number(crate::instance::default_tolerance())
    );
    x += "  <ModelVariables>\n";
    for var in &exported.variables {
        let tag = match var.kind {
            Kind::Float64 => "Float64",
            Kind::Boolean => "Boolean",
        };
        let (causality, variability) = match (var.causality, var.kind) {
            (Causality::Independent, _) => ("independent", "continuous"),
            (Causality::Parameter, _) => ("parameter", "fixed"),
            (Causality::Input, Kind::Boolean) => ("input", "discrete"),
            (Causality::Input, Kind::Float64) => ("input", "continuous"),
            (Causality::Output, _) => ("output", "continuous"),
        };
        let _ = write!(
            x,
            r#"    <{tag} name="{}" valueReference="{}" causality="{causality}" variability="{variability}" description="{}""#,
            escape(&var.name),
            var.value_reference,
            escape(&var.description)
        );
        if let Some(unit) = var.unit {
            let _ = write!(x, r#" unit="{}""#, escape(unit));
        }
        // FMI's bounds are closed: an open one is left out (the instance refuses the bound itself, naming the range).
        if var.kind == Kind::Float64 {
            if let (Some(min), false) = (var.min, var.open.0) {
                let _ = write!(x, r#" min="{}""#, number(min));
            }
            if let (Some(max), false) = (var.max, var.open.1) {
                let _ = write!(x, r#" max="{}""#, number(max));
            }
        }
        if let Some(start) = var.start {
            let start = match var.kind {
                Kind::Float64 => number(start),
                Kind::Boolean => (start != 0.0).to_string(),
            };
            let _ = write!(x, r#" start="{start}""#);
        }
        x += "/>\n";
    }
    x += "  </ModelVariables>\n";
    x += "  <ModelStructure>\n";
    let outputs: Vec<u32> = exported
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    for vr in &outputs {
        let _ = writeln!(x, r#"    <Output valueReference="{vr}"/>"#);
    }
    for vr in &outputs {
        let _ = writeln!(x, r#"    <InitialUnknown valueReference="{vr}"/>"#);
    }
    x += "  </ModelStructure>\n";
    x += "</fmiModelDescription>\n";
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use dorsal_core::Vehicle;

    #[test]
    fn the_description_lists_every_variable_once_with_its_reference() {
        let vehicle = Vehicle::preset("remus100-trakht2019").unwrap();
        let exported = Exported::new(vehicle, Dof::Six).unwrap();
        let xml = model_description(&exported, None);
        for v in &exported.variables {
            let needle = format!(r#"name="{}" valueReference="{}""#, v.name, v.value_reference);
            assert_eq!(xml.matches(&needle).count(), 1, "{}", v.name);
        }
        for name in [
            "x_m",
            "heading_deg",
            "r_deg_s",
            "speed_m_s",
            "rudder_deg",
            "dorsal_erected",
            "stern_planes_deg",
        ] {
            assert!(xml.contains(&format!(r#"name="{name}""#)), "{name}");
        }
        assert!(xml.contains(&exported.token()));
        assert_eq!(escape(r#"a<b & "c""#), "a&lt;b &amp; &quot;c&quot;");
    }
}
