//! The model's inputs by name, for sensitivity and uncertainty studies: every number of the vehicle file by its
//! dotted path (`drag.hull_crossflow_cd`, `mass.center_of_gravity_m[2]`), and every overridable derived coefficient
//! as `coefficients.NAME` (set through the vehicle's `[coefficients]` table).

use serde_json::Value;

use super::coefficients::OVERRIDABLE;
use super::motion::Model;
use super::vehicle::{Vehicle, VehicleError};

/// What an input is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InputKind {
    /// A number of the vehicle file.
    Input,
    /// A derived coefficient, overridden.
    Coefficient,
}

/// One named input and its nominal value.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedInput {
    /// The vehicle-file path, or `coefficients.NAME`.
    pub name: String,
    /// Input or coefficient.
    pub kind: InputKind,
    /// The nominal value (SI, or the file's unit).
    pub value: f64,
}

/// The prefix of coefficient names.
const COEFFICIENT_PREFIX: &str = "coefficients.";

/// Every number of the vehicle file (tables `[coefficients]` and `[uncertainty]` excepted), then every overridable
/// coefficient of its model, in file order.
pub fn all(vehicle: &Vehicle, model: &Model) -> Vec<NamedInput> {
    let mut out = Vec::new();
    let tree = serde_json::to_value(vehicle).expect("a vehicle serialises");
    walk(&tree, String::new(), &mut out);
    let table = super::table::coefficient_table(model);
    for key in OVERRIDABLE {
        let value = table
            .iter()
            .find(|e| e.key == key)
            .map(|e| e.value)
            .expect("an overridable key is in the table");
        out.push(NamedInput {
            name: format!("{COEFFICIENT_PREFIX}{key}"),
            kind: InputKind::Coefficient,
            value,
        });
    }
    out
}

fn walk(value: &Value, path: String, out: &mut Vec<NamedInput>) {
    match value {
        Value::Number(n) => out.push(NamedInput {
            name: path,
            kind: InputKind::Input,
            value: n.as_f64().expect("a finite number"),
        }),
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                walk(item, format!("{path}[{i}]"), out);
            }
        }
        Value::Object(map) => {
            for (key, item) in map {
                if path.is_empty() && (key == "coefficients" || key == "uncertainty") {
                    continue;
                }
                let child = if path.is_empty() {
                    key.clone()
                } else {
                    format!("{path}.{key}")
                };
                walk(item, child, out);
            }
        }
        _ => {}
    }
}

/// Whether `name` is a number of the vehicle file or an overridable coefficient; `tree` is the vehicle serialised
/// (`serde_json::to_value`, made once for all the names to check).
pub fn is_known(tree: &Value, name: &str) -> bool {
    if let Some(key) = name.strip_prefix(COEFFICIENT_PREFIX) {
        return OVERRIDABLE.contains(&key);
    }
    locate(tree, name).is_some_and(Value::is_number)
}

/// The parts of a dotted path with `[i]` indices (`mass.center_of_gravity_m[2]`), `None` if malformed.
fn parts(name: &str) -> Option<Vec<(&str, Option<usize>)>> {
    name.split('.')
        .map(|part| match part.split_once('[') {
            Some((key, rest)) => Some((key, Some(rest.strip_suffix(']')?.parse::<usize>().ok()?))),
            None => Some((part, None)),
        })
        .collect()
}

/// The JSON node at a dotted path.
fn locate<'a>(tree: &'a Value, name: &str) -> Option<&'a Value> {
    let mut node = tree;
    for (key, index) in parts(name)? {
        node = node.get(key)?;
        if let Some(i) = index {
            node = node.get(i)?;
        }
    }
    Some(node)
}

/// The JSON node at a dotted path, for writing.
fn locate_mut<'a>(tree: &'a mut Value, name: &str) -> Option<&'a mut Value> {
    let mut node = tree;
    for (key, index) in parts(name)? {
        node = node.get_mut(key)?;
        if let Some(i) = index {
            node = node.get_mut(i)?;
        }
    }
    Some(node)
}

/// Why an input could not be set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// No number of the vehicle file has this path.
    #[error("{0}: no such input")]
    NoSuch(String),
    /// The path names something that is not a number.
    #[error("{0}: not a number")]
    NotANumber(String),
    /// The file's tree did not round-trip (a bug).
    #[error("{0}")]
    Tree(String),
    /// The changed vehicle is out of range.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
}

/// The vehicle with one input set to `value`: a file number by its path, or a coefficient as an override. The
/// result is validated again (a value out of range is an error naming the field).
pub fn with_input(vehicle: &Vehicle, name: &str, value: f64) -> Result<Vehicle, InputError> {
    with_inputs(vehicle, &[(name, value)])
}

/// The vehicle with several inputs set at once (one round trip through the file's tree, one validation).
pub fn with_inputs(vehicle: &Vehicle, changes: &[(&str, f64)]) -> Result<Vehicle, InputError> {
    let mut coefficients = Vec::new();
    let mut tree = serde_json::to_value(vehicle).map_err(|e| InputError::Tree(e.to_string()))?;
    for &(name, value) in changes {
        if let Some(key) = name.strip_prefix(COEFFICIENT_PREFIX) {
            coefficients.push((key, value));
            continue;
        }
        let node = locate_mut(&mut tree, name).ok_or_else(|| InputError::NoSuch(name.to_string()))?;
        if !node.is_number() {
            return Err(InputError::NotANumber(name.to_string()));
        }
        *node = Value::from(value);
    }
    let mut v: Vehicle = serde_json::from_value(tree).map_err(|e| InputError::Tree(e.to_string()))?;
    for (key, value) in coefficients {
        v.coefficients.insert(key.to_string(), value);
    }
    v.validate()?;
    Ok(v)
}
