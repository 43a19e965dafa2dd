//! TOML files read strictly: a field that takes a table takes only a table. Serde's derived structs also accept
//! a sequence, read by position (`initial = [0.3, 50.0, 45.0]` would start a run at 50 m depth); [`from_str`]
//! parses as usual, then compares the file with what was read, written back: where the file has an array and the
//! value read is a table, the file is refused, naming the field.

use serde::de::DeserializeOwned;
use serde::Serialize;

/// Parses `text` as a `T`, refusing an array where `T` has a table; the error names the field (`initial`,
/// `step[2].when.yaw_rate_steady`).
pub fn from_str<T: DeserializeOwned + Serialize>(text: &str) -> Result<T, String> {
    let value: T = toml::from_str(text).map_err(|e| e.to_string().trim_end().to_string())?;
    let file: toml::Table = toml::from_str(text).map_err(|e| e.to_string().trim_end().to_string())?;
    let read = toml::Value::try_from(&value).map_err(|e| e.to_string())?;
    if let toml::Value::Table(read) = &read {
        check_tables(&file, read, "")?;
    }
    Ok(value)
}

/// Walks the file's table beside the table read, refusing an array where a table was read.
fn check_tables(file: &toml::Table, read: &toml::Table, path: &str) -> Result<(), String> {
    for (key, given) in file {
        if let Some(read) = read.get(key) {
            let field = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            check_value(given, read, &field)?;
        }
    }
    Ok(())
}

/// One value of the walk of [`check_tables`].
fn check_value(given: &toml::Value, read: &toml::Value, field: &str) -> Result<(), String> {
    match (given, read) {
        (toml::Value::Table(g), toml::Value::Table(r)) => check_tables(g, r, field),
        (toml::Value::Array(_), toml::Value::Table(_)) => Err(format!(
            "field `{field}`: takes a table (`{field} = {{ key = value, … }}` or a `[{field}]` section), not an array"
        )),
        (toml::Value::Array(g), toml::Value::Array(r)) => g
            .iter()
            .zip(r)
            .enumerate()
            .try_for_each(|(i, (g, r))| check_value(g, r, &format!("{field}[{i}]"))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        a: f64,
        b: f64,
    }

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Outer {
        inner: Inner,
        #[serde(default)]
        list: Vec<Inner>,
        #[serde(default)]
        numbers: Vec<f64>,
    }

    #[test]
    fn tables_and_arrays_of_numbers_are_read() {
        let o: Outer =
            super::from_str("numbers = [1.0, 2.0]\ninner = { a = 1.0, b = 2.0 }\n[[list]]\na = 3.0\nb = 4.0\n")
                .unwrap();
        assert_eq!(o.inner, Inner { a: 1.0, b: 2.0 });
        assert_eq!(o.list.len(), 1);
        assert_eq!(o.numbers, vec![1.0, 2.0]);
    }

    #[test]
    fn an_array_for_a_table_is_refused_naming_the_field() {
        // Serde alone reads it by position.
        let lax: Outer = toml::from_str("inner = [1.0, 2.0]\n").unwrap();
        assert_eq!(lax.inner, Inner { a: 1.0, b: 2.0 });
        let err = super::from_str::<Outer>("inner = [1.0, 2.0]\n").unwrap_err();
        assert!(err.starts_with("field `inner`: takes a table"), "{err}");
        let err = super::from_str::<Outer>("inner = { a = 1.0, b = 2.0 }\nlist = [[1.0, 2.0]]\n").unwrap_err();
        assert!(err.starts_with("field `list[0]`: takes a table"), "{err}");
    }
}
