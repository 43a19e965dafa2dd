//! A standard maneuver's parameters given by keyword, as a caller outside the command line gives them (the Python
//! package's `turn(rudder=10, duration=40, dof=6)`): the values by name, taken one by one by the maneuver that
//! reads them ([`crate::maneuvers::StandardManeuver::from_keywords`]), and the run's settings every maneuver shares
//! ([`RunOptions`]). Every problem is a [`ParameterError`] naming the keyword as the caller wrote it.

use std::collections::BTreeMap;

use super::error::{ParameterError, Shown};
use crate::engine::current::Current;
use crate::engine::limits::MAX_SAMPLE_RATE_HZ;
use crate::engine::program::Maneuver;
use crate::model::motion::Dof;

/// One keyword's value.
#[derive(Debug, Clone, PartialEq)]
pub enum KeywordValue {
    /// A whole number.
    Integer(i64),
    /// A number.
    Number(f64),
    /// A yes/no switch.
    Flag(bool),
    /// A text (a choice, a range `START:STOP:STEP`, a current `SPEED@DIR`).
    Text(String),
    /// A list of numbers.
    Numbers(Vec<f64>),
}

impl std::fmt::Display for KeywordValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Integer(i) => write!(f, "{i}"),
            Self::Number(v) => write!(f, "{v:?}"),
            Self::Flag(b) => write!(f, "{b}"),
            Self::Text(t) => write!(f, "{t:?}"),
            Self::Numbers(v) => write!(f, "{v:?}"),
        }
    }
}

impl Shown for KeywordValue {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for &KeywordValue {
    fn shown(&self) -> String {
        self.to_string()
    }
}

/// The keywords given, each taken (and so checked) once; [`Keywords::finish`] refuses any left over.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Keywords {
    given: BTreeMap<String, KeywordValue>,
}

/// A keyword's problem.
fn bad(name: &'static str, value: impl Shown, reason: impl Into<String>) -> ParameterError {
    ParameterError::new(name, value, reason)
}

impl Keywords {
    /// No keywords.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds keyword `name` (a later value of the same name replaces an earlier one).
    pub fn insert(&mut self, name: impl Into<String>, value: KeywordValue) {
        self.given.insert(name.into(), value);
    }

    /// Whether keyword `name` is still there to take.
    pub fn contains(&self, name: &str) -> bool {
        self.given.contains_key(name)
    }

    /// Takes a finite number (a whole number is one too).
    pub fn number(&mut self, name: &'static str) -> Result<Option<f64>, ParameterError> {
        match self.given.remove(name) {
            None => Ok(None),
            Some(KeywordValue::Number(v)) if v.is_finite() => Ok(Some(v)),
            Some(KeywordValue::Integer(i)) => Ok(Some(i as f64)),
            Some(KeywordValue::Number(v)) => Err(bad(name, v, "not a finite number")),
            Some(other) => Err(bad(name, other, "expected a number")),
        }
    }

    /// Takes a number greater than 0.
    pub fn positive(&mut self, name: &'static str) -> Result<Option<f64>, ParameterError> {
        match self.number(name)? {
            Some(v) if v <= 0.0 => Err(bad(name, v, "must be greater than 0")),
            v => Ok(v),
        }
    }

    /// Takes a count (a whole number, at least 0).
    pub fn count(&mut self, name: &'static str) -> Result<Option<usize>, ParameterError> {
        match self.given.remove(name) {
            None => Ok(None),
            Some(KeywordValue::Integer(i)) => usize::try_from(i)
                .map(Some)
                .map_err(|_| bad(name, i, "expected a whole number, at least 0")),
            Some(other) => Err(bad(name, other, "expected a whole number")),
        }
    }

    /// Takes a switch (absent: off).
    pub fn flag(&mut self, name: &'static str) -> Result<bool, ParameterError> {
        match self.given.remove(name) {
            None => Ok(false),
            Some(KeywordValue::Flag(b)) => Ok(b),
            Some(other) => Err(bad(name, other, "expected True or False")),
        }
    }

    /// Takes one of `choices` (a text).
    pub fn choice(
        &mut self,
        name: &'static str,
        choices: &[&'static str],
    ) -> Result<Option<&'static str>, ParameterError> {
        match self.given.remove(name) {
            None => Ok(None),
            Some(KeywordValue::Text(t)) => choices.iter().find(|c| **c == t).copied().map(Some).ok_or_else(|| {
                bad(
                    name,
                    format!("{t:?}"),
                    format!("expected one of {}", choices.join(", ")),
                )
            }),
            Some(other) => Err(bad(name, other, format!("expected one of {}", choices.join(", ")))),
        }
    }

    /// Takes a list of numbers: a list, one number, or a text `START:STOP:STEP` or `A,B,C` (what `parse` reads).
    pub fn numbers(
        &mut self,
        name: &'static str,
        parse: impl Fn(&str) -> Result<Vec<f64>, String>,
    ) -> Result<Option<Vec<f64>>, ParameterError> {
        match self.given.remove(name) {
            None => Ok(None),
            Some(KeywordValue::Numbers(v)) => match v.iter().find(|x| !x.is_finite()) {
                Some(x) => Err(bad(name, *x, "not a finite number")),
                None => Ok(Some(v)),
            },
            Some(KeywordValue::Number(v)) if v.is_finite() => Ok(Some(vec![v])),
            Some(KeywordValue::Integer(i)) => Ok(Some(vec![i as f64])),
            Some(KeywordValue::Text(t)) => parse(&t)
                .map(Some)
                .map_err(|reason| bad(name, format!("{t:?}"), reason)),
            Some(other) => Err(bad(name, other, "expected a list of numbers")),
        }
    }

    /// Takes keyword `name` as given, for a reading of its own.
    pub fn take(&mut self, name: &str) -> Option<KeywordValue> {
        self.given.remove(name)
    }

    /// Refuses any keyword not taken, as not one of maneuver `of`'s.
    pub fn finish(self, of: &'static str) -> Result<(), KeywordError> {
        match self.given.into_keys().next() {
            None => Ok(()),
            Some(keyword) => Err(KeywordError::Unexpected { keyword, of }),
        }
    }
}

/// Why keywords do not make a maneuver: a value out of range or of the wrong type, or a keyword it does not take.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KeywordError {
    /// A keyword's value is wrong (its [`ParameterError::field`] is the keyword).
    #[error("{} {}: {}", .0.field, .0.value, .0.reason)]
    Parameter(#[from] ParameterError),
    /// A keyword the maneuver does not take.
    #[error("{keyword}: unexpected keyword argument of {of}")]
    Unexpected {
        /// The keyword as given.
        keyword: String,
        /// The maneuver's key.
        of: &'static str,
    },
    /// No standard maneuver has this key.
    #[error("maneuver {0:?}: not a standard maneuver")]
    UnknownManeuver(String),
}

/// The run's settings that every standard maneuver shares: DOF, output sample rate, the 6-DOF start depth and
/// autopilots, the current.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// The DOF, where given (else the maneuver's own default).
    pub dof: Option<Dof>,
    /// The 6-DOF start depth that the depth autopilot holds (m), where given.
    pub depth_m: Option<f64>,
    /// 6-DOF open loop: no depth autopilot.
    pub no_autopilot: bool,
    /// 6-DOF: the heading left to the propeller's torque.
    pub no_heading_hold: bool,
    /// The output sample rate (Hz).
    pub sample_rate_hz: f64,
    /// A current, where given.
    pub current: Option<Current>,
    /// The waves, where given (docs/waves.md).
    pub waves: Option<crate::waves::SeaState>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            dof: None,
            depth_m: None,
            no_autopilot: false,
            no_heading_hold: false,
            sample_rate_hz: DEFAULT_SAMPLE_RATE_HZ,
            current: None,
            waves: None,
        }
    }
}

/// The output sample rate when none is given (Hz).
pub const DEFAULT_SAMPLE_RATE_HZ: f64 = 50.0;

/// The deepest start depth (m).
pub const MAX_DEPTH_M: f64 = 11_000.0;

impl RunOptions {
    /// Takes the shared keywords: `dof` (3 or 6), `depth` (m), `no_autopilot`, `no_heading_hold`, `sample_rate`
    /// (Hz), `current` (`(speed m/s, direction deg toward)`, or a text `SPEED@DIR`) and `waves` (a text
    /// `KEY=VALUE,…`, [`crate::waves::SeaState::parse`]).
    pub fn from_keywords(kw: &mut Keywords) -> Result<Self, ParameterError> {
        let dof = match kw.given.remove("dof") {
            None => None,
            Some(KeywordValue::Integer(3)) => Some(Dof::Three),
            Some(KeywordValue::Integer(6)) => Some(Dof::Six),
            Some(other) => return Err(bad("dof", other, "expected 3 or 6")),
        };
        let depth_m = kw.number("depth")?;
        if let Some(depth) = depth_m {
            if !(0.0..=MAX_DEPTH_M).contains(&depth) {
                return Err(bad("depth", depth, format!("allowed [0, {MAX_DEPTH_M}] m")));
            }
        }
        let sample_rate_hz = kw.positive("sample_rate")?.unwrap_or(DEFAULT_SAMPLE_RATE_HZ);
        if sample_rate_hz > MAX_SAMPLE_RATE_HZ {
            return Err(bad(
                "sample_rate",
                sample_rate_hz,
                format!("at most {MAX_SAMPLE_RATE_HZ} Hz"),
            ));
        }
        let current = match kw.given.remove("current") {
            None => None,
            Some(KeywordValue::Numbers(v)) if v.len() == 2 => Some(Current::uniform(v[0], v[1])),
            Some(KeywordValue::Text(t)) => {
                Some(parse_current(&t).map_err(|reason| bad("current", format!("{t:?}"), reason))?)
            }
            Some(other) => {
                return Err(bad(
                    "current",
                    other,
                    "expected (speed_m_s, direction_deg) or 'SPEED@DIR'",
                ))
            }
        };
        if let Some(c) = &current {
            c.validate().map_err(|e| bad("current", "", e.reason))?;
        }
        let waves = match kw.given.remove("waves") {
            None => None,
            Some(KeywordValue::Text(t)) => {
                Some(crate::waves::SeaState::parse(&t).map_err(|reason| bad("waves", format!("{t:?}"), reason))?)
            }
            Some(other) => {
                return Err(bad(
                    "waves",
                    other,
                    "expected 'height=H,period=T[,direction=DEG]' or 'spectrum=jonswap|pm,hs=H,tp=T[,…]'",
                ))
            }
        };
        Ok(Self {
            dof,
            depth_m,
            no_autopilot: kw.flag("no_autopilot")?,
            no_heading_hold: kw.flag("no_heading_hold")?,
            sample_rate_hz,
            current,
            waves,
        })
    }

    /// Checks the 6-DOF-only settings against the DOF the maneuver runs in (`default_dof` where none is given).
    pub fn check(&self, default_dof: Dof) -> Result<(), ParameterError> {
        if self.dof.unwrap_or(default_dof) == Dof::Three {
            for (given, name) in [
                (self.depth_m.is_some(), "depth"),
                (self.no_autopilot, "no_autopilot"),
                (self.no_heading_hold, "no_heading_hold"),
            ] {
                if given {
                    return Err(bad(name, "", "needs `dof` 6"));
                }
            }
        }
        Ok(())
    }

    /// Applies the settings to a maneuver's program: DOF (where given), sample rate, the start depth (where the
    /// program does not set its own: a depth change starts at its `from_`), autopilots, current.
    pub fn apply(&self, mut maneuver: Maneuver) -> Maneuver {
        if let Some(dof) = self.dof {
            maneuver.dof = dof;
        }
        maneuver.sample_rate_hz = self.sample_rate_hz;
        if maneuver.initial.depth_m.is_none() {
            maneuver.initial.depth_m = self.depth_m;
        }
        if self.no_autopilot {
            maneuver.autopilot.depth_hold = Some(false);
        }
        if self.no_heading_hold {
            maneuver.autopilot.heading_hold = Some(false);
        }
        if self.current.is_some() {
            maneuver.current.clone_from(&self.current);
        }
        if self.waves.is_some() {
            maneuver.waves.clone_from(&self.waves);
        }
        maneuver
    }
}

/// Parses `SPEED@DIR`: a uniform current of SPEED m/s flowing toward DIR degrees clockwise from north (x), checked
/// against its bounds; the error says what is wrong with the text.
pub fn parse_current(text: &str) -> Result<Current, String> {
    let (speed, direction) = text.split_once('@').ok_or_else(|| {
        format!("`{text}`: expected SPEED@DIR (m/s @ degrees toward, clockwise from north), e.g. 0.3@90")
    })?;
    let number = |s: &str, what: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("`{text}`: the {what} `{s}` is not a number"))
    };
    let current = Current::uniform(number(speed, "speed")?, number(direction, "direction")?);
    current.validate().map_err(|e| format!("`{text}`: {}", e.reason))?;
    Ok(current)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keywords(pairs: &[(&str, KeywordValue)]) -> Keywords {
        let mut kw = Keywords::new();
        for (name, value) in pairs {
            kw.insert(*name, value.clone());
        }
        kw
    }

    #[test]
    fn each_keyword_is_taken_once_and_a_leftover_is_named() {
        let mut kw = keywords(&[
            ("rudder", KeywordValue::Integer(10)),
            ("fin_x", KeywordValue::Number(0.1)),
        ]);
        assert_eq!(kw.number("rudder").unwrap(), Some(10.0));
        assert_eq!(kw.number("rudder").unwrap(), None);
        let e = kw.finish("turn").unwrap_err();
        assert_eq!(e.to_string(), "fin_x: unexpected keyword argument of turn");
    }

    #[test]
    fn wrong_types_name_the_keyword() {
        let mut kw = keywords(&[
            ("rudder", KeywordValue::Text("abc".into())),
            ("switches", KeywordValue::Numbers(vec![1.0, 2.0])),
            ("duration", KeywordValue::Number(-1.0)),
            ("lanes", KeywordValue::Integer(-1)),
            ("rate", KeywordValue::Number(f64::NAN)),
        ]);
        assert_eq!(kw.number("rudder").unwrap_err().field, "rudder");
        assert_eq!(kw.count("switches").unwrap_err().field, "switches");
        assert_eq!(kw.positive("duration").unwrap_err().field, "duration");
        assert_eq!(kw.count("lanes").unwrap_err().field, "lanes");
        assert_eq!(kw.number("rate").unwrap_err().field, "rate");
    }

    #[test]
    fn the_shared_options_are_checked_and_applied() {
        let mut kw = keywords(&[
            ("dof", KeywordValue::Integer(6)),
            ("depth", KeywordValue::Number(12.0)),
            ("current", KeywordValue::Numbers(vec![0.3, 90.0])),
            ("sample_rate", KeywordValue::Integer(10)),
        ]);
        let options = RunOptions::from_keywords(&mut kw).unwrap();
        assert_eq!(options.dof, Some(Dof::Six));
        assert_eq!(options.sample_rate_hz, 10.0);
        assert!(options.check(Dof::Three).is_ok());
        let three = RunOptions {
            dof: Some(Dof::Three),
            ..options.clone()
        };
        assert_eq!(three.check(Dof::Six).unwrap_err().field, "depth");
        for (name, value) in [
            ("dof", KeywordValue::Text("six".into())),
            ("current", KeywordValue::Numbers(vec![9.0, 0.0])),
            ("sample_rate", KeywordValue::Integer(5000)),
            ("depth", KeywordValue::Number(-1.0)),
        ] {
            let e = RunOptions::from_keywords(&mut keywords(&[(name, value)])).unwrap_err();
            assert_eq!(e.field, name, "{e}");
        }
    }
}
