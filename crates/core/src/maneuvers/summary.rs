//! The text summaries of the standard maneuvers: what was run (vehicle, fin, angles, DOF), each metric with its
//! unit and what it means, and the program's events one line each. The numbers are the metrics' own, shown as
//! their `--json` serialisation.

use std::fmt::Write as _;

use serde_json::Value;

use crate::format::{fixed, significant};

use super::standard::LabelledRun;
use crate::model::vehicle::Vehicle;

/// A summary being written.
pub struct Summary {
    text: String,
}

impl Summary {
    /// Starts with what was run: `{vehicle} — {what}, dorsal fin {…}, {dof}-DOF`.
    pub fn new(vehicle: &Vehicle, what: &str, runs: &[LabelledRun]) -> Self {
        let dof = runs.first().map_or(3, |r| r.run.maneuver().dof.count());
        let text = format!(
            "{} — {what}, dorsal fin {}, {dof}-DOF\n",
            vehicle.name,
            vehicle.dorsal_fin.describe()
        );
        Self { text }
    }

    /// A metric: its name, its value(s), its unit and what it is.
    pub fn metric(&mut self, name: &str, value: &impl serde::Serialize, unit: &str, meaning: &str) {
        let shown = serde_json::to_value(value).map_or("—".to_string(), |v| shown(&v));
        let _ = writeln!(self.text, "  {name:<24} {shown:>10} {unit:<6} {meaning}");
    }

    /// A line of its own (a heading, a note).
    pub fn line(&mut self, text: &str) {
        let _ = writeln!(self.text, "  {text}");
    }

    /// Every run's events, one line each (time, what fired), in time order: the program's steps that fired and a
    /// mission's leg switches (located on the dense output); a run with none says so.
    pub fn events(&mut self, runs: &[LabelledRun]) {
        for r in runs {
            let mut events: Vec<(f64, String)> = r.run.events().iter().map(|e| (e.time_s, e.label.clone())).collect();
            let spans = r.run.result().leg_spans().unwrap_or_default();
            for pair in spans.windows(2) {
                let (ended, next) = (pair[0], pair[1]);
                events.push((
                    ended.end_s,
                    format!(
                        "leg {} → {} ends, leg {} → {} starts",
                        ended.leg,
                        ended.leg + 1,
                        next.leg,
                        next.leg + 1
                    ),
                ));
            }
            events.sort_by(|a, b| a.0.total_cmp(&b.0));
            if events.is_empty() {
                let _ = writeln!(self.text, "  events ({}): none", r.label);
                continue;
            }
            let _ = writeln!(self.text, "  events ({}):", r.label);
            for (t, label) in events {
                let _ = writeln!(self.text, "    t = {t:8.3} s  {label}");
            }
        }
    }

    /// The summary's text.
    pub fn finish(self) -> String {
        self.text
    }
}

/// A metric as the lab's live panel shows it: three decimals and its unit; `None` while unknown or not finite.
pub fn live_value(v: Option<f64>, unit: &str) -> Option<String> {
    v.filter(|x| x.is_finite()).map(|x| format!("{} {unit}", fixed(x, 3)))
}

/// A list of metrics (one per switch) as the lab's live panel shows it; `None` while empty.
pub fn live_list(v: &[f64], unit: &str) -> Option<String> {
    (!v.is_empty()).then(|| {
        let items: Vec<String> = v.iter().map(|&x| fixed(x, 2)).collect();
        format!("{} {unit}", items.join(", "))
    })
}

/// A labelled live row.
pub fn row(name: &str, v: Option<String>) -> super::standard::MetricRow {
    (name.to_string(), v)
}

/// A JSON value as a summary shows it: numbers to 4 significant figures, lists inline, null as —.
fn shown(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or(n.to_string(), |v| significant(v, 4)),
        Value::Array(items) => items.iter().map(shown).collect::<Vec<_>>().join(", "),
        Value::Bool(b) => if *b { "yes" } else { "no" }.to_string(),
        Value::Null => "—".to_string(),
        Value::String(s) => s.clone(),
        Value::Object(_) => "(see --json)".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_at_a_glance() {
        assert_eq!(shown(&serde_json::json!(4.96727)), "4.967");
        assert_eq!(shown(&serde_json::json!(-0.0)), "0");
        assert_eq!(shown(&serde_json::json!([1.0, 2.5])), "1.000, 2.500");
        assert_eq!(shown(&Value::Null), "—");
    }
}
