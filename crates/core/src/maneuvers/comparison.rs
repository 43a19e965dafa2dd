//! `--compare`: a maneuver's metrics with the dorsal fin and without it, and the difference of every number the
//! two share, as one type (what the CLI prints with `--json` and the Python package returns).

use serde::Serialize;
use serde_json::Value;

/// The metrics with and without the fin and their difference (%).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The metrics with the fin (the subcommand's `--json` object).
    pub with_fin: Value,
    /// The metrics without it.
    pub without_fin: Value,
    /// 100·(with − without)/|without| for every number both have ([`difference_pct`]).
    pub difference_pct: Value,
}

impl Comparison {
    /// The comparison of metrics `with_fin` against `without_fin`.
    pub fn new(with_fin: Value, without_fin: Value) -> Self {
        let difference_pct = difference_pct(&with_fin, &without_fin);
        Self {
            with_fin,
            without_fin,
            difference_pct,
        }
    }
}

/// 100·(a − b)/|b| for every number of `with` that `without` has too (arrays of numbers element by element; time
/// series and lists of points are left out); equal numbers differ by 0 % (0 against 0 included), a number against 0
/// by no percentage (null).
pub fn difference_pct(with: &Value, without: &Value) -> Value {
    match (with, without) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap_or(f64::NAN), b.as_f64().unwrap_or(f64::NAN));
            let d = if a == b { 0.0 } else { 100.0 * (a - b) / b.abs() };
            if d.is_finite() {
                Value::from(d)
            } else {
                Value::Null
            }
        }
        // A per-switch metric compares element by element; a time series or a list of points is not a metric.
        (Value::Array(a), Value::Array(b)) if a.iter().chain(b).all(Value::is_number) => {
            Value::Array(a.iter().zip(b).map(|(x, y)| difference_pct(x, y)).collect())
        }
        (Value::Object(a), Value::Object(b)) => Value::Object(
            a.iter()
                .filter_map(|(k, v)| {
                    let d = difference_pct(v, b.get(k)?);
                    (!d.is_null() && d != Value::Object(Default::default())).then(|| (k.clone(), d))
                })
                .collect(),
        ),
        _ => Value::Null,
    }
}
