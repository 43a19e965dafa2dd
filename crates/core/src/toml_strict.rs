//! TOML files read strictly: a field that takes a table (a struct or a map) takes only a table. Serde's derived
//! structs also accept a sequence, read by position (`initial = [0.3, 50.0, 45.0]` would start a run at 50 m
//! depth); [`from_str`] reads through a deserializer that wraps toml's and refuses a sequence wherever a table is
//! expected, naming the field by its path (`step[2].when.yaw_rate_steady`).

use std::cell::RefCell;
use std::rc::Rc;

use serde::de::{self, DeserializeOwned, DeserializeSeed, IntoDeserializer, Visitor};

/// Parses `text` as a `T`, refusing an array where `T` has a table; the error names the field.
pub fn from_str<T: DeserializeOwned>(text: &str) -> Result<T, String> {
    let toml = toml::Deserializer::parse(text).map_err(|e| e.to_string().trim_end().to_string())?;
    let strict = Strict {
        inner: toml,
        path: Rc::default(),
    };
    T::deserialize(strict).map_err(|e| e.to_string().trim_end().to_string())
}

/// Reads a parsed table as a `T`, as strictly as [`from_str`] (the errors name fields, not lines).
pub fn from_table<T: DeserializeOwned>(table: toml::Table) -> Result<T, String> {
    let strict = Strict {
        inner: toml::Value::Table(table),
        path: Rc::default(),
    };
    T::deserialize(strict).map_err(|e| e.to_string().trim_end().to_string())
}

/// The path of the value being read: keys, and `[i]` for the elements of an array.
type Path = Rc<RefCell<Vec<String>>>;

/// The dotted form of a path (`step[0].when`).
fn path_text(path: &Path) -> String {
    let mut text = String::new();
    for part in path.borrow().iter() {
        if !text.is_empty() && !part.starts_with('[') {
            text.push('.');
        }
        text.push_str(part);
    }
    text
}

/// The refusal of an array where a table is expected.
fn not_a_table<E: de::Error>(path: &Path) -> E {
    let field = path_text(path);
    if field.contains('[') {
        return E::custom(format!(
            "field `{field}`: takes a table (`{{ key = value, … }}`), not an array"
        ));
    }
    E::custom(format!(
        "field `{field}`: takes a table (`{field} = {{ key = value, … }}` or a `[{field}]` section), not an array"
    ))
}

/// The wrapped deserializer.
struct Strict<D> {
    inner: D,
    path: Path,
}

/// A wrapped visitor; `table` when it is a struct's or a map's, which must not be given a sequence.
struct Visit<V> {
    inner: V,
    path: Path,
    table: bool,
}

impl<V> Visit<V> {
    fn new(inner: V, path: &Path, table: bool) -> Self {
        Self {
            inner,
            path: path.clone(),
            table,
        }
    }
}

/// Forwards the `deserialize_*` methods that take only a visitor, wrapping it.
macro_rules! forward {
    ($($method:ident),* $(,)?) => {
        $(
            fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, D::Error> {
                self.inner.$method(Visit::new(visitor, &self.path, false))
            }
        )*
    };
}

impl<'de, D: de::Deserializer<'de>> de::Deserializer<'de> for Strict<D> {
    type Error = D::Error;

    forward!(
        deserialize_any,
        deserialize_bool,
        deserialize_i8,
        deserialize_i16,
        deserialize_i32,
        deserialize_i64,
        deserialize_i128,
        deserialize_u8,
        deserialize_u16,
        deserialize_u32,
        deserialize_u64,
        deserialize_u128,
        deserialize_f32,
        deserialize_f64,
        deserialize_char,
        deserialize_str,
        deserialize_string,
        deserialize_bytes,
        deserialize_byte_buf,
        deserialize_option,
        deserialize_unit,
        deserialize_seq,
        deserialize_identifier,
        deserialize_ignored_any,
    );

    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, D::Error> {
        self.inner.deserialize_map(Visit::new(visitor, &self.path, true))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        self.inner
            .deserialize_struct(name, fields, Visit::new(visitor, &self.path, true))
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(self, name: &'static str, visitor: V) -> Result<V::Value, D::Error> {
        self.inner
            .deserialize_unit_struct(name, Visit::new(visitor, &self.path, false))
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(self, name: &'static str, visitor: V) -> Result<V::Value, D::Error> {
        self.inner
            .deserialize_newtype_struct(name, Visit::new(visitor, &self.path, false))
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, D::Error> {
        self.inner
            .deserialize_tuple(len, Visit::new(visitor, &self.path, false))
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        self.inner
            .deserialize_tuple_struct(name, len, Visit::new(visitor, &self.path, false))
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        // toml says only "wanted string or table" of another value where an enum is expected: name the field.
        let path = self.path.clone();
        self.inner
            .deserialize_enum(name, variants, Visit::new(visitor, &self.path, false))
            .map_err(|e| {
                if e.to_string().contains("wanted string or table") {
                    de::Error::custom(format!(
                        "field `{}`: takes a table (or, where it has one, a variant's name), not this value",
                        path_text(&path)
                    ))
                } else {
                    e
                }
            })
    }

    fn is_human_readable(&self) -> bool {
        self.inner.is_human_readable()
    }
}

/// Forwards the `visit_*` methods that take a plain value.
macro_rules! visit {
    ($($method:ident($ty:ty)),* $(,)?) => {
        $(
            fn $method<E: de::Error>(self, v: $ty) -> Result<V::Value, E> {
                self.inner.$method(v)
            }
        )*
    };
}

impl<'de, V: Visitor<'de>> Visitor<'de> for Visit<V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        self.inner.expecting(f)
    }

    visit!(
        visit_bool(bool),
        visit_i8(i8),
        visit_i16(i16),
        visit_i32(i32),
        visit_i64(i64),
        visit_i128(i128),
        visit_u8(u8),
        visit_u16(u16),
        visit_u32(u32),
        visit_u64(u64),
        visit_u128(u128),
        visit_f32(f32),
        visit_f64(f64),
        visit_char(char),
        visit_str(&str),
        visit_borrowed_str(&'de str),
        visit_string(String),
        visit_bytes(&[u8]),
        visit_borrowed_bytes(&'de [u8]),
        visit_byte_buf(Vec<u8>),
    );

    fn visit_none<E: de::Error>(self) -> Result<V::Value, E> {
        self.inner.visit_none()
    }

    fn visit_unit<E: de::Error>(self) -> Result<V::Value, E> {
        self.inner.visit_unit()
    }

    fn visit_some<D: de::Deserializer<'de>>(self, d: D) -> Result<V::Value, D::Error> {
        self.inner.visit_some(Strict {
            inner: d,
            path: self.path,
        })
    }

    fn visit_newtype_struct<D: de::Deserializer<'de>>(self, d: D) -> Result<V::Value, D::Error> {
        self.inner.visit_newtype_struct(Strict {
            inner: d,
            path: self.path,
        })
    }

    fn visit_seq<A: de::SeqAccess<'de>>(self, seq: A) -> Result<V::Value, A::Error> {
        // An internally tagged enum is read through serde's buffer, which would take a sequence by position too.
        if self.table || Expecting(&self.inner).to_string().starts_with("internally tagged enum") {
            return Err(not_a_table(&self.path));
        }
        self.inner.visit_seq(Seq {
            inner: seq,
            path: self.path,
            index: 0,
        })
    }

    fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<V::Value, A::Error> {
        self.inner.visit_map(Map {
            inner: map,
            path: self.path,
        })
    }

    fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<V::Value, A::Error> {
        self.inner.visit_enum(Enum {
            inner: data,
            path: self.path,
        })
    }
}

/// What a visitor expects, as text.
struct Expecting<'a, V>(&'a V);

impl<'de, V: Visitor<'de>> std::fmt::Display for Expecting<'_, V> {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        self.0.expecting(f)
    }
}

/// A seed whose value is read through [`Strict`].
struct Seed<S> {
    inner: S,
    path: Path,
}

impl<'de, S: DeserializeSeed<'de>> DeserializeSeed<'de> for Seed<S> {
    type Value = S::Value;

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<S::Value, D::Error> {
        self.inner.deserialize(Strict {
            inner: d,
            path: self.path,
        })
    }
}

/// A seed of a key (or an enum's variant name) that pushes it onto the path.
struct Key<S> {
    inner: S,
    path: Path,
}

impl<'de, S: DeserializeSeed<'de>> DeserializeSeed<'de> for Key<S> {
    type Value = S::Value;

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<S::Value, D::Error> {
        let key = <String as de::Deserialize>::deserialize(d)?;
        self.path.borrow_mut().push(key.clone());
        self.inner.deserialize(key.into_deserializer())
    }
}

/// The elements of an array, each one's index on the path while it is read.
struct Seq<A> {
    inner: A,
    path: Path,
    index: usize,
}

impl<'de, A: de::SeqAccess<'de>> de::SeqAccess<'de> for Seq<A> {
    type Error = A::Error;

    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, A::Error> {
        self.path.borrow_mut().push(format!("[{}]", self.index));
        self.index += 1;
        let element = self.inner.next_element_seed(Seed {
            inner: seed,
            path: self.path.clone(),
        });
        self.path.borrow_mut().pop();
        element
    }

    fn size_hint(&self) -> Option<usize> {
        self.inner.size_hint()
    }
}

/// The entries of a table, each one's key on the path while its value is read.
struct Map<A> {
    inner: A,
    path: Path,
}

impl<'de, A: de::MapAccess<'de>> de::MapAccess<'de> for Map<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, A::Error> {
        self.inner.next_key_seed(Key {
            inner: seed,
            path: self.path.clone(),
        })
    }

    fn next_value_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<S::Value, A::Error> {
        let value = self.inner.next_value_seed(Seed {
            inner: seed,
            path: self.path.clone(),
        });
        self.path.borrow_mut().pop();
        value
    }

    fn size_hint(&self) -> Option<usize> {
        self.inner.size_hint()
    }
}

/// An enum's value: its variant's name on the path while its content is read.
struct Enum<A> {
    inner: A,
    path: Path,
}

impl<'de, A: de::EnumAccess<'de>> de::EnumAccess<'de> for Enum<A> {
    type Error = A::Error;
    type Variant = Variant<A::Variant>;

    fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Self::Variant), A::Error> {
        let (value, variant) = self.inner.variant_seed(Key {
            inner: seed,
            path: self.path.clone(),
        })?;
        Ok((
            value,
            Variant {
                inner: variant,
                path: self.path,
            },
        ))
    }
}

/// An enum variant's content; a struct variant takes a table only.
struct Variant<A> {
    inner: A,
    path: Path,
}

impl<A> Variant<A> {
    /// Pops the variant's name once its content is read.
    fn done<T>(self, result: T) -> T {
        self.path.borrow_mut().pop();
        result
    }
}

impl<'de, A: de::VariantAccess<'de>> de::VariantAccess<'de> for Variant<A> {
    type Error = A::Error;

    fn unit_variant(self) -> Result<(), A::Error> {
        let path = self.path.clone();
        let result = self.inner.unit_variant();
        Variant { inner: (), path }.done(result)
    }

    fn newtype_variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<S::Value, A::Error> {
        let path = self.path.clone();
        let result = self.inner.newtype_variant_seed(Seed {
            inner: seed,
            path: path.clone(),
        });
        Variant { inner: (), path }.done(result)
    }

    fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, A::Error> {
        let path = self.path.clone();
        let result = self.inner.tuple_variant(len, Visit::new(visitor, &path, false));
        Variant { inner: (), path }.done(result)
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        let path = self.path.clone();
        let result = self.inner.struct_variant(fields, Visit::new(visitor, &path, true));
        Variant { inner: (), path }.done(result)
    }
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        a: f64,
        b: f64,
    }

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(rename_all = "snake_case")]
    enum When {
        TimeS(f64),
        Steady { tolerance: f64, min_s: f64 },
    }

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Step {
        #[serde(default)]
        label: Option<String>,
        when: When,
    }

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Outer {
        inner: Inner,
        #[serde(default)]
        step: Vec<Step>,
        #[serde(default)]
        numbers: Vec<f64>,
        #[serde(default)]
        maybe: Option<Inner>,
    }

    #[test]
    fn tables_and_arrays_of_numbers_are_read() {
        let text = "numbers = [1.0, 2.0]\ninner = { a = 1.0, b = 2.0 }\nmaybe = { a = 3.0, b = 4.0 }\n\
                    [[step]]\nwhen = { time_s = 1.0 }\n[[step]]\nlabel = \"s\"\nwhen = { steady = { tolerance = 0.1, min_s = 2.0 } }\n";
        let o: Outer = super::from_str(text).unwrap();
        assert_eq!(o.inner, Inner { a: 1.0, b: 2.0 });
        assert_eq!(o.maybe, Some(Inner { a: 3.0, b: 4.0 }));
        assert_eq!(
            o.step[1].when,
            When::Steady {
                tolerance: 0.1,
                min_s: 2.0
            }
        );
        assert_eq!(o.numbers, vec![1.0, 2.0]);
    }

    #[test]
    fn an_array_for_a_table_is_refused_naming_the_field_whatever_its_length() {
        // Serde alone reads it by position.
        let lax: Outer = toml::from_str("inner = [1.0, 2.0]\n").unwrap();
        assert_eq!(lax.inner, Inner { a: 1.0, b: 2.0 });
        for (text, field) in [
            ("inner = [1.0, 2.0]\n", "inner"),
            ("inner = []\n", "inner"),
            ("inner = { a = 1.0, b = 2.0 }\nmaybe = [1.0]\n", "maybe"),
            ("inner = { a = 1.0, b = 2.0 }\nstep = [[\"x\", { time_s = 1.0 }]]\n", "step[0]"),
            ("inner = { a = 1.0, b = 2.0 }\nstep = [[]]\n", "step[0]"),
            (
                "inner = { a = 1.0, b = 2.0 }\n[[step]]\nwhen = { time_s = 1.0 }\n[[step]]\nwhen = { steady = [0.1] }\n",
                "step[1].when.steady",
            ),
        ] {
            let err = super::from_str::<Outer>(text).unwrap_err();
            assert!(err.contains(&format!("field `{field}`: takes a table")), "{text}: {err}");
        }
    }
}
