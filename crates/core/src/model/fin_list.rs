//! A vehicle file's erectable fins as a `[[fin]]` list (issue 31, `docs/fins.md`): each fin named, mounted above
//! or below the hull, and linked by name to the fin whose angle and erection it follows. The model has the fins
//! the thesis's motivation asks for — one on the centre plane above the hull (the dorsal fin, which the fin
//! commands drive) and one below it (the anal fin) — so the list is read into the file's `[dorsal_fin]` and
//! `[ventral_fin]` tables, and whatever the list says that the model cannot hold is refused naming its entry
//! (`fin[1].mount`), as are errors found later in a fin's numbers (`fin[1].x_m`, not `ventral_fin.x_m`).

use super::vehicle::VehicleError;

/// Where a list's fins went: the tables each entry became, by its index in the list.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FinNames {
    /// (table, `fin[i]`) for each entry.
    tables: Vec<(&'static str, String)>,
}

/// Rewrites a parsed vehicle file whose fins are a `[[fin]]` list into its `[dorsal_fin]` / `[ventral_fin]` form;
/// a file without a list is returned as it is. The entries' names, mounts and links are checked here.
pub fn into_tables(mut file: toml::Table) -> Result<(toml::Table, FinNames), VehicleError> {
    let Some(list) = file.remove("fin") else {
        return Ok((file, FinNames::default()));
    };
    let bad = |field: String, reason: String| VehicleError::Inconsistent { fields: field, reason };
    if file.contains_key("dorsal_fin") || file.contains_key("ventral_fin") {
        return Err(bad(
            "fin".into(),
            "give the erectable fins either as [dorsal_fin] and [ventral_fin] tables or as a [[fin]] list, not \
             both"
                .into(),
        ));
    }
    let toml::Value::Array(entries) = list else {
        return Err(bad("fin".into(), "takes a list of tables ([[fin]] sections)".into()));
    };
    let mut names: Vec<String> = Vec::new();
    let mut mounts: Vec<&'static str> = Vec::new();
    let mut tables: Vec<toml::Table> = Vec::new();
    for (i, entry) in entries.into_iter().enumerate() {
        let at = |key: &str| format!("fin[{i}].{key}");
        let toml::Value::Table(mut entry) = entry else {
            return Err(bad(format!("fin[{i}]"), "takes a table ([[fin]] section)".into()));
        };
        let name = match entry.remove("name") {
            Some(toml::Value::String(name)) if !name.trim().is_empty() => name,
            Some(_) => return Err(bad(at("name"), "takes a non-empty text".into())),
            None => return Err(bad(at("name"), "missing: every fin is named (a link names it)".into())),
        };
        if names.contains(&name) {
            return Err(bad(at("name"), format!("`{name}` names two fins")));
        }
        let mount = match entry.remove("mount") {
            Some(toml::Value::String(m)) if m == "above" => "above",
            Some(toml::Value::String(m)) if m == "below" => "below",
            Some(other) => {
                return Err(bad(
                    at("mount"),
                    format!(
                        "{other}: a fin stands on the hull's centre plane, \"above\" (the dorsal fin) or \"below\" \
                         (the anal fin); a fin at another roll angle around the hull is not modelled (its lift \
                         would have a heave part the 3-DOF model does not have)"
                    ),
                ))
            }
            None => return Err(bad(at("mount"), "missing: \"above\" or \"below\"".into())),
        };
        if mounts.contains(&mount) {
            return Err(bad(
                at("mount"),
                format!(
                    "two fins {mount} the hull occupy the same place: the centre plane {mount} the hull holds one \
                     erectable fin"
                ),
            ));
        }
        names.push(name);
        mounts.push(mount);
        tables.push(entry);
    }
    let Some(above) = mounts.iter().position(|m| *m == "above") else {
        return Err(bad(
            "fin".into(),
            "the list has no fin above the hull: the dorsal fin, which the fin commands drive, is one of them".into(),
        ));
    };
    let mut fin_names = FinNames::default();
    for (i, mut table) in tables.into_iter().enumerate() {
        let at = |key: &str| format!("fin[{i}].{key}");
        let linked = table.contains_key("linked_to");
        if let Some(link) = table.remove("linked_to") {
            let toml::Value::String(target) = link else {
                return Err(bad(at("linked_to"), "takes a fin's name".into()));
            };
            let Some(j) = names.iter().position(|n| *n == target) else {
                return Err(bad(
                    at("linked_to"),
                    format!("no fin is named `{target}` (the list names {})", names.join(", ")),
                ));
            };
            if j == i || i == above {
                return Err(bad(
                    at("linked_to"),
                    format!(
                        "a circular link: `{}` drives itself (the fin commands drive the fin above; only the fin \
                         below follows it)",
                        names[above]
                    ),
                ));
            }
            table.insert("linked".into(), toml::Value::Boolean(true));
        }
        if table.contains_key("linked") && !linked {
            return Err(bad(
                at("linked"),
                "the list names the fin followed: linked_to = \"NAME\" (`linked` is the [ventral_fin] table's)".into(),
            ));
        }
        let section = if i == above { "dorsal_fin" } else { "ventral_fin" };
        file.insert(section.into(), toml::Value::Table(table));
        fin_names.tables.push((section, format!("fin[{i}]")));
    }
    Ok((file, fin_names))
}

impl FinNames {
    /// `error` with each fin table's fields named by the list's entry (`ventral_fin.x_m` is `fin[1].x_m`).
    pub fn rename(&self, error: VehicleError) -> VehicleError {
        if self.tables.is_empty() {
            return error;
        }
        let rename = |text: &str| {
            self.tables.iter().fold(text.to_string(), |t, (table, entry)| {
                t.replace(&format!("{table}."), &format!("{entry}."))
                    .replace(&format!("`{table}`"), &format!("`{entry}`"))
            })
        };
        match error {
            VehicleError::Parse(text) => VehicleError::Parse(rename(&text)),
            VehicleError::OutOfRange { field, value, allowed } => VehicleError::OutOfRange {
                field: rename(&field),
                value,
                allowed,
            },
            VehicleError::BadEntry { field, reason } => VehicleError::BadEntry {
                field: rename(&field),
                reason,
            },
            VehicleError::Inconsistent { fields, reason } => VehicleError::Inconsistent {
                fields: rename(&fields),
                reason: rename(&reason),
            },
            other => other,
        }
    }
}
