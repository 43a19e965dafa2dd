//! A standard maneuver's parameters as data: one [`Parameter`] per keyword names the field it sets, what kind of
//! value it takes, its unit and its meaning, once. The command line builds its flags and their help from them, the
//! sweep its axes, the Python package its keyword functions; the defaults are the spec's [`Default`], read back
//! through serde ([`default_text`]). Text that names another keyword writes it in backquotes (`` `dof` ``), so that
//! each front end names it its own way (`--dof`, `dof`: [`name_keywords`]).

use serde::Serialize;

/// What kind of value a parameter takes (and so how a front end reads it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum ParameterKind {
    /// A finite number, of either sign.
    Number,
    /// A number greater than 0.
    Positive,
    /// A whole number, at least 0.
    Count,
    /// One of a few names.
    Choice {
        /// The names with what each means.
        choices: &'static [Choice],
    },
    /// A yes/no switch, off unless given.
    Switch,
    /// A list of angles (deg): `START:STOP:STEP` or `A,B,C` as text, or a list of numbers.
    Angles {
        /// The default as its text (`25:-25:2.5`).
        default: &'static str,
    },
}

/// One name a [`ParameterKind::Choice`] admits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Choice {
    /// The name.
    pub name: &'static str,
    /// What it means.
    pub help: &'static str,
}

/// Whether a caller must give a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Presence {
    /// It must be given (the turn's rudder angle).
    Required,
    /// The spec's [`Default`] holds it when not given.
    Defaulted,
    /// It may be left out, and then means nothing (a zig-zag run to its last check of yaw, not for a duration).
    Optional,
}

/// One parameter of a standard maneuver: its keyword (Python's keyword argument; with `--` and hyphens the command
/// line's flag: `turn_duration` is `--turn-duration`, `from_` is `--from`), the field of the spec it sets (named so
/// in files, the sweep's columns and the checks' errors), its kind, its unit as a value name, its meaning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Parameter {
    /// The keyword.
    pub keyword: &'static str,
    /// The spec's field it sets.
    pub field: &'static str,
    /// The kind of value.
    #[serde(flatten)]
    pub kind: ParameterKind,
    /// The value's name in help, with its unit (`DEG`, `S`, `M`, `N`).
    pub value_name: &'static str,
    /// What it sets, with its unit and range (one sentence, no final period).
    pub help: &'static str,
    /// Whether it must be given.
    pub presence: Presence,
    /// Whether a caller may give it by position (the leading parameters of a Python function).
    pub positional: bool,
}

impl Parameter {
    /// A parameter of `kind` that the spec's default holds, given by keyword only.
    pub const fn new(
        keyword: &'static str,
        field: &'static str,
        kind: ParameterKind,
        value_name: &'static str,
        help: &'static str,
    ) -> Self {
        Self {
            keyword,
            field,
            kind,
            value_name,
            help,
            presence: Presence::Defaulted,
            positional: false,
        }
    }

    /// The same, to be given.
    pub const fn required(mut self) -> Self {
        self.presence = Presence::Required;
        self
    }

    /// The same, meaning nothing when left out.
    pub const fn optional(mut self) -> Self {
        self.presence = Presence::Optional;
        self
    }

    /// The same, that a caller may give by position.
    pub const fn positional(mut self) -> Self {
        self.positional = true;
        self
    }
}

/// The text of the default of `parameter` in the default spec `defaults` (the spec serialised): `65` for 65.0 s,
/// `horizontal`, `4`; `None` where the parameter has no default ([`Presence::Required`], [`Presence::Optional`],
/// a switch).
pub fn default_text(parameter: &Parameter, defaults: &serde_json::Value) -> Option<String> {
    if parameter.presence != Presence::Defaulted {
        return None;
    }
    match parameter.kind {
        ParameterKind::Switch => None,
        ParameterKind::Angles { default } => Some(default.to_string()),
        _ => match defaults.get(parameter.field)? {
            serde_json::Value::String(s) => Some(s.clone()),
            serde_json::Value::Number(n) => Some(n.as_f64().map_or_else(|| n.to_string(), |v| v.to_string())),
            _ => None,
        },
    }
}

/// The keywords every maneuver takes beside its own (the run's settings, [`super::keywords::RunOptions`], and the
/// vehicle's): what a text may name in backquotes besides a maneuver's [`Parameter::keyword`]s.
pub const SHARED_KEYWORDS: &[&str] = &[
    "dof",
    "depth",
    "no_autopilot",
    "no_heading_hold",
    "sample_rate",
    "current",
    "waves",
    "vehicle",
    "dorsal_x",
    "dorsal_area",
    "dorsal_angle",
    "dorsal_span",
    "dorsal_root_chord",
    "dorsal_tip_chord",
    "dorsal_sweep",
    "no_dorsal",
    "ventral_x",
    "ventral_area",
    "ventral_angle",
    "ventral_span",
    "ventral_root_chord",
    "ventral_tip_chord",
    "ventral_sweep",
    "ventral_linked",
    "no_ventral",
];

/// `text` with each keyword written in backquotes (`` `no_dorsal` ``: one of `parameters`' keywords or of
/// [`SHARED_KEYWORDS`]) named by `name` (`--no-dorsal`, `no_dorsal`); other backquoted text (a value: `` `x` is not
/// a number ``) stays as it is.
pub fn name_keywords(text: &str, parameters: &[Parameter], name: impl Fn(&str) -> String) -> String {
    let known = |word: &str| SHARED_KEYWORDS.contains(&word) || parameters.iter().any(|p| p.keyword == word);
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find('`') {
        let Some(len) = rest[start + 1..].find('`') else {
            break;
        };
        let word = &rest[start + 1..start + 1 + len];
        out.push_str(&rest[..start]);
        if known(word) {
            out.push_str(&name(word));
        } else {
            out.push_str(&rest[start..start + len + 2]);
        }
        rest = &rest[start + len + 2..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_in_backquotes_are_named_by_the_front_end() {
        let flag = |k: &str| format!("--{}", k.replace('_', "-"));
        let own = [Parameter::new("fin", "fin", ParameterKind::Switch, "", "help")];
        assert_eq!(
            name_keywords("conflicts with `no_dorsal`; give `fin` always", &own, flag),
            "conflicts with --no-dorsal; give --fin always"
        );
        assert_eq!(name_keywords("`x` is not a number", &own, flag), "`x` is not a number");
        assert_eq!(name_keywords("no keyword", &own, flag), "no keyword");
        assert_eq!(name_keywords("an unclosed `quote", &own, flag), "an unclosed `quote");
    }

    #[test]
    fn a_default_is_read_from_the_spec_serialised() {
        let defaults = serde_json::json!({"duration_s": 65.0, "plane": "horizontal", "switches": 4});
        let p = |field, kind| Parameter::new("k", field, kind, "X", "help");
        assert_eq!(
            default_text(&p("duration_s", ParameterKind::Positive), &defaults).as_deref(),
            Some("65")
        );
        assert_eq!(
            default_text(&p("plane", ParameterKind::Choice { choices: &[] }), &defaults).as_deref(),
            Some("horizontal")
        );
        assert_eq!(
            default_text(&p("switches", ParameterKind::Count), &defaults).as_deref(),
            Some("4")
        );
        assert_eq!(
            default_text(&p("duration_s", ParameterKind::Positive).optional(), &defaults),
            None
        );
        assert_eq!(default_text(&p("reverse", ParameterKind::Switch), &defaults), None);
    }
}
