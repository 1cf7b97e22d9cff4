//! A strategy's phase enum from one list of variants and their names.
//!
//! Every phase machine needs the same three things of its phases: the enum (`phase as
//! usize` indexes per-phase tables), `ALL` in that order, and a snake-case `name` for
//! recordings and the binding. [`phase_enum!`] writes all three from one list, so a
//! phase and its name cannot drift apart.

/// `phase_enum! { /// docs  pub enum Name { /// docs  Variant => "name", ... } }`: the
/// enum (`Debug, Clone, Copy, PartialEq, Eq, Hash`, `#[repr(u8)]`, variants numbered
/// from 0 in order), `Name::ALL`, `Name::name` and, with the `serde` feature,
/// `Name::serialize_by_name`.
macro_rules! phase_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $($(#[$variant_meta:meta])* $variant:ident => $text:literal,)+
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(u8)]
        $vis enum $name {
            $($(#[$variant_meta])* $variant,)+
        }

        impl $name {
            /// Every phase, in order: `phase as usize` is its index here.
            pub const ALL: [$name; [$($text),+].len()] = [$($name::$variant),+];

            /// The snake-case name used in recordings and by the binding.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)+
                }
            }
        }

        #[cfg(feature = "serde")]
        impl $name {
            /// Per-phase values indexed by `phase as usize`, serialized as a map from each
            /// phase's name (for `#[serde(serialize_with = ...)]`).
            pub fn serialize_by_name<S: serde::Serializer>(
                values: &[i64; [$($text),+].len()],
                s: S,
            ) -> Result<S::Ok, S::Error> {
                s.collect_map($name::ALL.iter().map(|p| (p.name(), values[*p as usize])))
            }
        }
    };
}

pub(crate) use phase_enum;
