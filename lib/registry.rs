//! One registration per model family, in the manner of OpenFOAM's `makeRASModel` and LIGGGHTS'
//! model macros: a single `registry!` table per family gives its names in order, `from_name`,
//! `name` and the typed [`UnknownName`] error that every family shares. Adding a model to a
//! family is its file plus one line in the table.
//!
//! ```ignore
//! registry!(DragModel, "drag law", [
//!     "schiller_naumann" => DragModel::SchillerNaumann(SchillerNaumann),
//!     "di_felice" => DragModel::DiFelice(DiFelice::default()),
//! ]);
//! ```
//! The table's expression is the model with its default parameters; `name` matches on the
//! variant alone, so a model with other parameters keeps its name.

/// A name that no model of the family carries; lists the valid ones.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {kind} '{name}'; valid: {}", valid.join(", "))]
pub struct UnknownName {
    /// The family, e.g. "drag law".
    pub kind: &'static str,
    pub name: String,
    pub valid: Vec<&'static str>,
}

/// Families whose callers report errors as text take the message.
impl From<UnknownName> for String {
    fn from(e: UnknownName) -> String {
        e.to_string()
    }
}

/// The registration table of a model family (module doc). The first name of a variant is its
/// own; later names of the same variant are accepted aliases.
#[macro_export]
macro_rules! registry {
    ($ty:ty, $kind:literal, [$($name:literal => $make:expr),+ $(,)?]) => {
        impl $ty {
            /// Every accepted name, in table order.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The model registered under `name`, with its default parameters.
            pub fn from_name(name: &str) -> Result<Self, $crate::registry::UnknownName> {
                $(if name == $name {
                    return Ok($make);
                })+
                Err($crate::registry::UnknownName {
                    kind: $kind,
                    name: name.to_string(),
                    valid: Self::NAMES.to_vec(),
                })
            }

            /// The first name the table gives this model's variant.
            pub fn name(&self) -> &'static str {
                let me = std::mem::discriminant(self);
                $(if std::mem::discriminant(&$make) == me {
                    return $name;
                })+
                unreachable!("every variant of {} is registered", $kind)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Law {
        A(f64),
        B,
    }
    registry!(Law, "test law", ["a" => Law::A(1.0), "alias_a" => Law::A(1.0), "b" => Law::B]);

    #[test]
    fn one_table_gives_names_lookup_and_the_typed_error() {
        assert_eq!(Law::NAMES, ["a", "alias_a", "b"]);
        assert_eq!(Law::from_name("b").unwrap(), Law::B);
        assert_eq!(Law::from_name("alias_a").unwrap(), Law::A(1.0));
        // Other parameters, same name.
        assert_eq!(Law::A(7.0).name(), "a");
        let e = Law::from_name("c").unwrap_err();
        assert_eq!((e.kind, e.name.as_str()), ("test law", "c"));
        assert_eq!(e.to_string(), "unknown test law 'c'; valid: a, alias_a, b");
    }
}
