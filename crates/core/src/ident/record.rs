//! A free-running trial's record: the time and the measured channels (body velocities, rates, attitude, the
//! control surfaces), in SI units and radians, read from a CSV by a column mapping (`dorsal run --csv`'s names by
//! default) or given as arrays; noise may be added for a study of the estimate's spread.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Fewest samples any record may have.
pub const MIN_SAMPLES: usize = 30;

/// A measured channel of a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Channel {
    /// Time (s).
    Time,
    /// Surge velocity u (m/s).
    Surge,
    /// Sway velocity v (m/s, + to starboard).
    Sway,
    /// Yaw rate r (rad/s, + turning to starboard).
    YawRate,
    /// Heading ψ (rad).
    Heading,
    /// Rudder angle δr (rad, + turns to starboard).
    Rudder,
    /// Heave velocity w (m/s, + down).
    Heave,
    /// Pitch rate q (rad/s, + nose up).
    PitchRate,
    /// Pitch angle θ (rad, + nose up).
    Pitch,
    /// Depth z (m, + down).
    Depth,
    /// Stern-plane angle δs (rad, + pitches the nose down).
    SternPlane,
}

impl Channel {
    /// Every channel, in the order of a record.
    pub const ALL: [Channel; 11] = [
        Channel::Time,
        Channel::Surge,
        Channel::Sway,
        Channel::YawRate,
        Channel::Heading,
        Channel::Rudder,
        Channel::Heave,
        Channel::PitchRate,
        Channel::Pitch,
        Channel::Depth,
        Channel::SternPlane,
    ];

    /// The channel's key in a column mapping (`--column KEY=NAME`) and in JSON.
    pub fn key(self) -> &'static str {
        match self {
            Channel::Time => "time",
            Channel::Surge => "u",
            Channel::Sway => "v",
            Channel::YawRate => "r",
            Channel::Heading => "heading",
            Channel::Rudder => "rudder",
            Channel::Heave => "w",
            Channel::PitchRate => "q",
            Channel::Pitch => "pitch",
            Channel::Depth => "depth",
            Channel::SternPlane => "stern_plane",
        }
    }

    /// The channel for a mapping key.
    pub fn from_key(key: &str) -> Option<Channel> {
        Channel::ALL.into_iter().find(|c| c.key() == key)
    }

    /// What the channel is, in words.
    pub fn description(self) -> &'static str {
        match self {
            Channel::Time => "the time",
            Channel::Surge => "the surge velocity",
            Channel::Sway => "the sway velocity",
            Channel::YawRate => "the yaw rate",
            Channel::Heading => "the heading",
            Channel::Rudder => "the rudder angle",
            Channel::Heave => "the heave velocity",
            Channel::PitchRate => "the pitch rate",
            Channel::Pitch => "the pitch angle",
            Channel::Depth => "the depth",
            Channel::SternPlane => "the stern-plane angle",
        }
    }

    /// Its column in a `dorsal run --csv` time history.
    pub fn dorsal_column(self) -> &'static str {
        match self {
            Channel::Time => "time_s",
            Channel::Surge => "u_m_s",
            Channel::Sway => "v_m_s",
            Channel::YawRate => "r_deg_s",
            Channel::Heading => "heading_deg",
            Channel::Rudder => "rudder_deg",
            Channel::Heave => "w_m_s",
            Channel::PitchRate => "q_deg_s",
            Channel::Pitch => "pitch_deg",
            Channel::Depth => "z_m",
            Channel::SternPlane => "stern_plane_deg",
        }
    }

    /// An angle or an angular rate (its column is in degrees or radians).
    pub fn is_angular(self) -> bool {
        matches!(
            self,
            Channel::YawRate
                | Channel::Heading
                | Channel::Rudder
                | Channel::PitchRate
                | Channel::Pitch
                | Channel::SternPlane
        )
    }
}

/// The unit of an angular column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    /// Degrees (deg, deg/s).
    Degrees,
    /// Radians (rad, rad/s).
    Radians,
}

impl AngleUnit {
    /// The unit a column's name states by its suffix (`_deg`, `_deg_s`, `_rad`, `_rad_s`), if any.
    fn of_name(name: &str) -> Option<AngleUnit> {
        let name = name.to_ascii_lowercase();
        if name.ends_with("_deg") || name.ends_with("_deg_s") || name.ends_with("deg/s") {
            Some(AngleUnit::Degrees)
        } else if name.ends_with("_rad") || name.ends_with("_rad_s") || name.ends_with("rad/s") {
            Some(AngleUnit::Radians)
        } else {
            None
        }
    }

    /// Radians per unit.
    fn to_rad(self) -> f64 {
        match self {
            AngleUnit::Degrees => std::f64::consts::PI / 180.0,
            AngleUnit::Radians => 1.0,
        }
    }
}

/// Where each channel is in a CSV: its column's name and, for an angle, its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnMap {
    columns: Vec<(Channel, String, Option<AngleUnit>)>,
    mapped: Vec<Channel>,
}

impl Default for ColumnMap {
    /// `dorsal run --csv`'s columns.
    fn default() -> Self {
        Self {
            columns: Channel::ALL
                .iter()
                .map(|&c| (c, c.dorsal_column().to_string(), None))
                .collect(),
            mapped: Vec::new(),
        }
    }
}

impl ColumnMap {
    /// Maps a channel to a column from `KEY=NAME[:deg|rad]` (an angle's unit defaults to its name's suffix).
    pub fn set(&mut self, mapping: &str) -> Result<(), RecordError> {
        let bad = |reason: String| RecordError::Mapping {
            mapping: mapping.to_string(),
            reason,
        };
        let (key, column) = mapping
            .split_once('=')
            .ok_or_else(|| bad("expected KEY=COLUMN, e.g. r=yaw_rate:deg".into()))?;
        let channel = Channel::from_key(key.trim()).ok_or_else(|| {
            let keys: Vec<&str> = Channel::ALL.iter().map(|c| c.key()).collect();
            bad(format!("unknown channel '{key}' (one of {})", keys.join(", ")))
        })?;
        let (name, unit) = match column.rsplit_once(':') {
            Some((name, "deg")) => (name, Some(AngleUnit::Degrees)),
            Some((name, "rad")) => (name, Some(AngleUnit::Radians)),
            Some((_, other)) => return Err(bad(format!("unknown unit '{other}' (deg or rad)"))),
            None => (column, None),
        };
        let name = name.trim();
        if name.is_empty() {
            return Err(bad("the column's name is empty".into()));
        }
        if unit.is_some() && !channel.is_angular() {
            return Err(bad(format!("{} is not an angle: it is in SI units", channel.key())));
        }
        let entry = self
            .columns
            .iter_mut()
            .find(|(c, _, _)| *c == channel)
            .expect("every channel has a column");
        *entry = (channel, name.to_string(), unit);
        if !self.mapped.contains(&channel) {
            self.mapped.push(channel);
        }
        Ok(())
    }

    /// The column of a channel and its angle unit (explicit, or from the name's suffix).
    fn column(&self, channel: Channel) -> Result<(&str, f64), RecordError> {
        let (_, name, unit) = self
            .columns
            .iter()
            .find(|(c, _, _)| *c == channel)
            .expect("every channel has a column");
        if !channel.is_angular() {
            return Ok((name, 1.0));
        }
        let unit = unit
            .or_else(|| AngleUnit::of_name(name))
            .ok_or_else(|| RecordError::Unit {
                channel: channel.key(),
                column: name.clone(),
            })?;
        Ok((name, unit.to_rad()))
    }
}

/// Why a record cannot be read or used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordError {
    /// A `--column` mapping is malformed.
    #[error("--column {mapping}: {reason}")]
    Mapping {
        /// The mapping as given.
        mapping: String,
        /// What is wrong.
        reason: String,
    },
    /// An angular column's unit is neither given nor in its name.
    #[error(
        "column '{column}' ({channel}): its unit is not in its name; give it, e.g. --column {channel}={column}:deg"
    )]
    Unit {
        /// The channel's key.
        channel: &'static str,
        /// The column.
        column: String,
    },
    /// The file has no header line or no rows.
    #[error("the file is empty: a header line and rows of numbers are expected")]
    Empty,
    /// A column the model needs is not in the header.
    #[error(
        "column '{column}' ({channel}, {description}) is not in the file's header; map it with --column {channel}=NAME"
    )]
    MissingColumn {
        /// The channel's key.
        channel: &'static str,
        /// What it is.
        description: &'static str,
        /// The column looked for.
        column: String,
    },
    /// A cell is not a number.
    #[error("row {row}, column '{column}': '{text}' is not a number")]
    Cell {
        /// Row (1: the first after the header).
        row: usize,
        /// The column.
        column: String,
        /// The cell.
        text: String,
    },
    /// A value is NaN or infinite.
    #[error("row {row}, column '{column}': not a finite number")]
    NotFinite {
        /// Row (1: the first after the header).
        row: usize,
        /// The column.
        column: String,
    },
    /// Time does not increase.
    #[error("row {row}, column '{column}': time does not increase ({previous} then {time})")]
    TimeNotIncreasing {
        /// Row (1: the first after the header).
        row: usize,
        /// The time column.
        column: String,
        /// The time before (s).
        previous: f64,
        /// This row's time (s).
        time: f64,
    },
    /// Too few samples to identify anything.
    #[error("{samples} samples: at least {min} are needed")]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Samples needed.
        min: usize,
    },
    /// An array has another length than the time's.
    #[error("{channel}: {len} values for {samples} times")]
    Length {
        /// The channel's key.
        channel: &'static str,
        /// Its length.
        len: usize,
        /// The time's length.
        samples: usize,
    },
}

/// A trial's record: times (s, increasing) and the channels it holds, in SI units and radians (the heading
/// unwrapped).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    time_s: Vec<f64>,
    channels: Vec<(Channel, Vec<f64>)>,
}

impl Record {
    /// A record from arrays in SI units and radians; checks lengths, finiteness and that time increases.
    pub fn new(time_s: Vec<f64>, channels: Vec<(Channel, Vec<f64>)>) -> Result<Self, RecordError> {
        let key = Channel::Time.key();
        check_time(&time_s, key)?;
        for (channel, values) in &channels {
            if values.len() != time_s.len() {
                return Err(RecordError::Length {
                    channel: channel.key(),
                    len: values.len(),
                    samples: time_s.len(),
                });
            }
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(RecordError::NotFinite {
                    row: i + 1,
                    column: channel.key().to_string(),
                });
            }
        }
        let mut record = Self { time_s, channels };
        record.unwrap_heading();
        Ok(record)
    }

    /// Reads the channels `needed` (an error names a missing one) and `optional` (kept when present) from CSV text
    /// with a header line, by the column map.
    pub fn from_csv(
        text: &str,
        columns: &ColumnMap,
        needed: &[Channel],
        optional: &[Channel],
    ) -> Result<Self, RecordError> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<&str> = lines
            .next()
            .ok_or(RecordError::Empty)?
            .split(',')
            .map(str::trim)
            .collect();
        let found = locate(&header, columns, needed, optional)?;
        let mut values: Vec<Vec<f64>> = vec![Vec::new(); found.len()];
        for (row, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            for (column, values) in found.iter().zip(values.iter_mut()) {
                let text = cells.get(column.index).map_or("", |c| c.trim());
                let value: f64 = text.parse().map_err(|_| RecordError::Cell {
                    row: row + 1,
                    column: column.name.clone(),
                    text: text.to_string(),
                })?;
                values.push(value);
            }
        }
        Self::of_located(&found, values)
    }

    /// Reads the channels as [`Record::from_csv`] does from named columns of numbers (a table in memory: the
    /// columns' names, and one vector of values per name).
    pub fn from_named_columns(
        names: &[&str],
        values: &[&[f64]],
        columns: &ColumnMap,
        needed: &[Channel],
        optional: &[Channel],
    ) -> Result<Self, RecordError> {
        if values.len() != names.len() {
            return Err(RecordError::Length {
                channel: "(the columns)",
                len: values.len(),
                samples: names.len(),
            });
        }
        let found = locate(names, columns, needed, optional)?;
        let picked = found.iter().map(|c| values[c.index].to_vec()).collect();
        Self::of_located(&found, picked)
    }

    /// The record of the located columns' raw values (scaled to SI and radians here), checked.
    fn of_located(found: &[Located], mut values: Vec<Vec<f64>>) -> Result<Self, RecordError> {
        let samples = values[0].len();
        for (column, v) in found.iter().zip(values.iter_mut()) {
            if v.len() != samples {
                return Err(RecordError::Length {
                    channel: column.channel.key(),
                    len: v.len(),
                    samples,
                });
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(RecordError::NotFinite {
                    row: i + 1,
                    column: column.name.clone(),
                });
            }
            v.iter_mut().for_each(|x| *x *= column.scale);
        }
        let time_s = values.remove(0);
        check_time(&time_s, &found[0].name)?;
        let channels = found.iter().skip(1).map(|c| c.channel).zip(values).collect();
        let mut record = Self { time_s, channels };
        record.unwrap_heading();
        Ok(record)
    }

    /// The times (s).
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// No samples (never, for a checked record).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// A channel's values, if the record has it.
    pub fn channel(&self, channel: Channel) -> Option<&[f64]> {
        self.channels
            .iter()
            .find(|(c, _)| *c == channel)
            .map(|(_, v)| v.as_slice())
    }

    /// The record with a channel replaced (or added).
    pub fn with_channel(mut self, channel: Channel, values: Vec<f64>) -> Self {
        assert_eq!(values.len(), self.time_s.len(), "a channel has one value per sample");
        self.channels.retain(|(c, _)| *c != channel);
        self.channels.push((channel, values));
        self
    }

    /// The record with Gaussian noise on every channel but time: a standard deviation of `fraction` times the
    /// channel's own (about its mean), from a seeded generator (the same seed, the same noise).
    pub fn with_noise(&self, fraction: f64, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let channels = self
            .channels
            .iter()
            .map(|(channel, values)| {
                let sigma = fraction * standard_deviation(values);
                let noisy = match Normal::new(0.0, sigma) {
                    Ok(normal) if sigma > 0.0 => values.iter().map(|v| v + normal.sample(&mut rng)).collect(),
                    _ => values.clone(),
                };
                (*channel, noisy)
            })
            .collect();
        Self {
            time_s: self.time_s.clone(),
            channels,
        }
    }

    /// Removes the heading's 2π jumps (a heading logged in (−180°, 180°]).
    fn unwrap_heading(&mut self) {
        if let Some((_, psi)) = self.channels.iter_mut().find(|(c, _)| *c == Channel::Heading) {
            let tau = std::f64::consts::TAU;
            for i in 1..psi.len() {
                let jump = psi[i] - psi[i - 1];
                psi[i] -= tau * (jump / tau).round();
            }
        }
    }
}

/// A channel found among a table's columns: its column's name and index, and the scale to SI and radians.
struct Located {
    channel: Channel,
    name: String,
    index: usize,
    scale: f64,
}

/// Finds time, the channels `needed` (an error names a missing one) and `optional` (those mapped explicitly are
/// needed: a mis-mapped column is an error, never silently dropped) among the columns `header`.
fn locate<S: AsRef<str>>(
    header: &[S],
    columns: &ColumnMap,
    needed: &[Channel],
    optional: &[Channel],
) -> Result<Vec<Located>, RecordError> {
    let mut wanted = vec![(Channel::Time, true)];
    wanted.extend(needed.iter().map(|&c| (c, true)));
    wanted.extend(
        optional
            .iter()
            .map(|&c| (c, columns.mapped.contains(&c)))
            .filter(|(c, _)| !needed.contains(c)),
    );
    let mut found = Vec::new();
    for (channel, required) in wanted {
        let (name, scale) = columns.column(channel)?;
        match header.iter().position(|h| h.as_ref() == name) {
            Some(index) => found.push(Located {
                channel,
                name: name.to_string(),
                index,
                scale,
            }),
            None if required => {
                return Err(RecordError::MissingColumn {
                    channel: channel.key(),
                    description: channel.description(),
                    column: name.to_string(),
                })
            }
            None => {}
        }
    }
    Ok(found)
}

/// The standard deviation of values about their mean.
pub fn standard_deviation(values: &[f64]) -> f64 {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// Checks a time column: enough samples, finite and increasing.
fn check_time(time_s: &[f64], column: &str) -> Result<(), RecordError> {
    if time_s.len() < MIN_SAMPLES {
        return Err(RecordError::TooFewSamples {
            samples: time_s.len(),
            min: MIN_SAMPLES,
        });
    }
    if let Some(i) = time_s.iter().position(|t| !t.is_finite()) {
        return Err(RecordError::NotFinite {
            row: i + 1,
            column: column.to_string(),
        });
    }
    if let Some(i) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(RecordError::TimeNotIncreasing {
            row: i + 2,
            column: column.to_string(),
            previous: time_s[i],
            time: time_s[i + 1],
        });
    }
    Ok(())
}
