//! A file section's schema, declared once ([`section!`]): from one declaration a section gets
//! its reader (unknown keys refused, each default filled in, a missing required key named as
//! serde names it, so that `keys::or_missing` lists every one), its struct, and its keys as
//! `evsim keys`, `docs/keys.md`, `evsim new`'s template and the plausibility warnings take them.
//! A key the reader takes is in the list, and its documented default is the value the reader
//! fills in, by construction.

use super::{Example, Key, Need};

/// A section whose keys are listed.
pub(crate) trait Schema {
    /// The section's keys under `prefix` (`body`, `motor.unit[]`; "" for a file's top level),
    /// in file order, appended to `out`.
    fn keys(prefix: &str, out: &mut Vec<Key>);
}

/// A key of a section under `prefix`: its path is made once and kept for the program's life
/// (the key lists are built once, see `keys::Kind::keys`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn key_under(
    prefix: &str,
    name: &str,
    unit: &'static str,
    need: Need,
    valid: &'static str,
    typical: Option<(f64, f64)>,
    meaning: &'static str,
    example: Example,
) -> Key {
    let path = if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    };
    Key {
        path: Box::leak(path.into_boxed_str()),
        unit,
        need,
        valid,
        typical,
        meaning,
        example,
    }
}

/// A section read from an empty table: each of its keys its default (an error where one is
/// required).
pub(crate) fn from_empty<'de, T: serde::Deserialize<'de>, E: serde::de::Error>() -> Result<T, E> {
    T::deserialize(serde::de::value::MapDeserializer::<_, E>::new(
        std::iter::empty::<(&'de str, ())>(),
    ))
}

/// The keys of a section the template shows commented out: each set example commented.
pub(crate) fn commented(keys: &mut [Key]) {
    for k in keys {
        if let Example::Set(v) = k.example {
            k.example = Example::Commented(v);
        }
    }
}

/// `prefix.name`, or `name` at the top level.
pub(crate) fn nested(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    }
}

/// Declares a file section: a struct whose fields are the section's keys, each with what it
/// needs and its documentation:
///
/// ```ignore
/// section! {
///     /// `[body]`
///     #[derive(Debug, Clone)]
///     pub(crate) struct BodyFile {
///         mass_kg: f64 => (required) ["kg", "> 0", Some((300.0, 40_000.0)), "test mass", Set("1927.8")];
///         rotating_inertia_kg_m2: f64 => (default 0.0) ["kg·m²", "≥ 0", None, "...", Set("0.0")];
///         unit: UnitFile => (sections) [];
///     }
/// }
/// ```
///
/// A key's need is `(required)`, `(default EXPR)` (documented as the expression's text, or
/// `(default EXPR, shown "TEXT")`), `(given_or EXPR)` (a default the builder applies, where
/// whether the file gives the key matters: an `Option` in the struct, and the default's function
/// in the section's defaults type), `(optional "what its absence means")` or
/// `(alternative "the group")` (both `Option`s in the struct); a nested section is
/// `(section)`, `(section optional)`, `(section default)` or `(sections)` (an array of
/// tables), its keys listed by its own declaration.
macro_rules! section {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident, defaults $defaults:ident {
            $(
                $(#[$fattr:meta])*
                $fvis:vis $field:ident $(as $key:literal)? : $ty:ty => $need:tt $props:tt;
            )*
        }
    ) => {
        $(#[$meta])*
        #[derive(serde::Serialize)]
        $vis struct $name {
            $(
                $(#[$fattr])*
                $(#[serde(rename = $key)])?
                $fvis $field: $crate::keys::schema::section!(@type $need $ty),
            )*
        }

        #[doc = concat!("The documented defaults of [`", stringify!($name), "`]'s keys, a function each: the values the reader fills in, or the builder where the key's absence is meaningful (`given_or`).")]
        #[allow(dead_code)]
        $vis struct $defaults;

        #[allow(dead_code, non_snake_case)]
        impl $defaults {
            $( $crate::keys::schema::section!(@default_fn $need $field $ty); )*
        }

        const _: () = {
            #[derive(serde::Deserialize)]
            #[serde(deny_unknown_fields)]
            #[allow(non_snake_case)]
            struct Raw {
                $(
                    #[serde(default)]
                    $(#[serde(rename = $key)])?
                    $field: $crate::keys::schema::section!(@raw $need $ty),
                )*
            }

            impl<'de> serde::Deserialize<'de> for $name {
                fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                    let raw = Raw::deserialize(d)?;
                    Ok($name {
                        $(
                            $field: $crate::keys::schema::section!(
                                @value $need raw.$field, $crate::keys::schema::section!(@name $field $($key)?), D
                            ),
                        )*
                    })
                }
            }
        };

        impl $crate::keys::schema::Schema for $name {
            fn keys(prefix: &str, out: &mut Vec<$crate::keys::Key>) {
                $(
                $crate::keys::schema::section!(
                    @key $need $props $ty, prefix, $crate::keys::schema::section!(@name $field $($key)?), out
                );
            )*
            }
        }
    };

    // A key's name: the field's, or the one it is read as.
    (@name $field:ident $key:literal) => { $key };
    (@name $field:ident) => { stringify!($field) };

    // A default's function.
    (@default_fn (default $d:expr $(, shown $s:literal)?) $field:ident $ty:ty) => {
        #[doc = concat!("`", stringify!($field), "`'s default.")]
        pub(crate) fn $field() -> $ty { $d }
    };
    (@default_fn (given_or $d:expr $(, shown $s:literal)?) $field:ident $ty:ty) => {
        #[doc = concat!("`", stringify!($field), "`'s default, where the file leaves it out.")]
        pub(crate) fn $field() -> $ty { $d }
    };
    (@default_fn $need:tt $field:ident $ty:ty) => {};

    // The field's type in the struct.
    (@type (required) $ty:ty) => { $ty };
    (@type (given_or $d:expr $(, shown $s:literal)?) $ty:ty) => { Option<$ty> };
    (@type (default $d:expr $(, shown $s:literal)?) $ty:ty) => { $ty };
    (@type (optional $w:literal) $ty:ty) => { Option<$ty> };
    (@type (alternative $g:expr) $ty:ty) => { Option<$ty> };
    (@type (section) $ty:ty) => { $ty };
    (@type (section optional) $ty:ty) => { Option<$ty> };
    (@type (section default) $ty:ty) => { $ty };
    (@type (sections) $ty:ty) => { Option<Vec<$ty>> };
    (@type (sections default) $ty:ty) => { Vec<$ty> };

    // The field's type as read: every key may be left out.
    (@raw (sections $($o:ident)?) $ty:ty) => { Option<Vec<$ty>> };
    (@raw $need:tt $ty:ty) => { Option<$ty> };

    // The value the struct takes from what was read.
    (@value (required) $x:expr, $n:expr, $D:ident) => {
        $x.ok_or_else(|| <D::Error as serde::de::Error>::missing_field($n))?
    };
    (@value (default $d:expr $(, shown $s:literal)?) $x:expr, $n:expr, $D:ident) => {
        $x.unwrap_or_else(|| $d)
    };
    (@value (optional $w:literal) $x:expr, $n:expr, $D:ident) => { $x };
    (@value (given_or $d:expr $(, shown $s:literal)?) $x:expr, $n:expr, $D:ident) => { $x };
    (@value (alternative $g:expr) $x:expr, $n:expr, $D:ident) => { $x };
    (@value (section) $x:expr, $n:expr, $D:ident) => {
        $x.ok_or_else(|| <D::Error as serde::de::Error>::missing_field($n))?
    };
    (@value (section optional) $x:expr, $n:expr, $D:ident) => { $x };
    (@value (section default) $x:expr, $n:expr, $D:ident) => {
        match $x {
            Some(v) => v,
            None => $crate::keys::schema::from_empty::<_, D::Error>()?,
        }
    };
    (@value (sections) $x:expr, $n:expr, $D:ident) => { $x };
    (@value (sections default) $x:expr, $n:expr, $D:ident) => { $x.unwrap_or_default() };

    // The field's keys.
    (@key (section $($o:ident)?) [$($c:ident)?] $ty:ty, $prefix:expr, $n:expr, $out:expr) => {{
        #[allow(unused_variables)]
        let from = $out.len();
        <$ty as $crate::keys::schema::Schema>::keys(&$crate::keys::schema::nested($prefix, $n), $out);
        $( $crate::keys::schema::section!(@$c $out, from); )?
    }};
    (@key (sections $($o:ident)?) [$($c:ident)?] $ty:ty, $prefix:expr, $n:expr, $out:expr) => {{
        #[allow(unused_variables)]
        let from = $out.len();
        <$ty as $crate::keys::schema::Schema>::keys(
            &format!("{}[]", $crate::keys::schema::nested($prefix, $n)),
            $out,
        );
        $( $crate::keys::schema::section!(@$c $out, from); )?
    }};
    // A section the template shows commented out (one of another form of its parent).
    (@commented $out:expr, $from:expr) => {
        $crate::keys::schema::commented(&mut $out[$from..])
    };
    (@key $need:tt [$unit:expr, $valid:expr, $typical:expr, $meaning:expr, $example:expr] $ty:ty, $prefix:expr, $n:expr, $out:expr) => {
        $out.push($crate::keys::schema::key_under(
            $prefix,
            $n,
            $unit,
            $crate::keys::schema::section!(@need $need),
            $valid,
            $typical,
            $meaning,
            {
                #[allow(unused_imports)]
                use $crate::keys::Example::*;
                $example
            },
        ))
    };

    // What the key list says of a key's need.
    (@need (required)) => { $crate::keys::Need::Required };
    (@need (default $d:expr, shown $s:literal)) => { $crate::keys::Need::Default($s) };
    (@need (default $d:expr)) => { $crate::keys::Need::Default(stringify!($d)) };
    (@need (given_or $d:expr, shown $s:literal)) => { $crate::keys::Need::Default($s) };
    (@need (given_or $d:expr)) => { $crate::keys::Need::Default(stringify!($d)) };
    (@need (optional $w:literal)) => { $crate::keys::Need::Optional($w) };
    (@need (alternative $g:expr)) => { $crate::keys::Need::Alternative($g) };
}
pub(crate) use section;

#[cfg(test)]
mod tests {
    use super::*;

    section! {
        /// A section to test the declaration with.
        #[derive(Debug, Clone, PartialEq)]
        pub(crate) struct Probe, defaults ProbeDefaults {
            mass_kg: f64 => (required) ["kg", "> 0", Some((300.0, 40_000.0)), "a mass", Set("1500.0")];
            efficiency: f64 => (default 1.0) ["", "0 to 1", None, "an efficiency", Commented("0.9")];
            kind: String => (default "map".to_string(), shown "\"map\"") ["", "a name", None, "a kind", Omitted];
            limit_kw: f64 => (optional "no limit") ["kW", "> 0", None, "a limit", Omitted];
            density: f64 => (given_or 1.2) ["kg/m³", "> 0", None, "a density", Omitted];
            inner: Inner => (section optional) [];
            items: Inner => (sections) [];
            flavour as "type": String => (default "a".to_string(), shown "\"a\"") ["", "a name", None, "a renamed key", Set("\"a\"")];
            more as "entry": Inner => (sections default) [commented];
            quiet: Quiet => (section default) [];
        }
    }

    section! {
        /// A section whose keys all have defaults.
        #[derive(Debug, Clone, PartialEq)]
        pub(crate) struct Quiet, defaults QuietDefaults {
            level: f64 => (default 2.5) ["", "any", None, "a level", Set("2.5")];
        }
    }

    section! {
        /// A nested section.
        #[derive(Debug, Clone, PartialEq)]
        pub(crate) struct Inner, defaults InnerDefaults {
            share: f64 => (required) ["", "0 to 1", None, "a share", Set("0.5")];
        }
    }

    #[test]
    fn one_declaration_gives_the_reader_its_defaults_and_the_key_list() {
        let p: Probe = toml::from_str("mass_kg = 1200.0\n[inner]\nshare = 0.3").unwrap();
        assert_eq!(
            (p.mass_kg, p.efficiency, p.kind.as_str(), p.limit_kw),
            (1200.0, 1.0, "map", None)
        );
        assert_eq!(p.inner, Some(Inner { share: 0.3 }));
        let e = toml::from_str::<Probe>("efficiency = 0.5")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing field `mass_kg`"), "{e}");
        let e = toml::from_str::<Probe>("mass_kg = 1.0\nmass_lb = 2.0")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown field `mass_lb`") && e.contains("`mass_kg`"),
            "{e}"
        );
        let mut keys = Vec::new();
        Probe::keys("body", &mut keys);
        let paths: Vec<&str> = keys.iter().map(|k| k.path).collect();
        assert_eq!(
            paths,
            [
                "body.mass_kg",
                "body.efficiency",
                "body.kind",
                "body.limit_kw",
                "body.density",
                "body.inner.share",
                "body.items[].share",
                "body.type",
                "body.entry[].share",
                "body.quiet.level",
            ]
        );
        assert_eq!(
            (p.flavour.as_str(), p.more.len(), p.quiet.level),
            ("a", 0, 2.5)
        );
        let p: Probe =
            toml::from_str("mass_kg = 1.0\ntype = \"b\"\n[[entry]]\nshare = 0.1").unwrap();
        assert_eq!((p.flavour.as_str(), p.more[0].share), ("b", 0.1));
        let e = toml::from_str::<Probe>("mass_kg = 1.0\nflavour = \"b\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `flavour`"), "{e}");
        assert_eq!(keys[6].example, Example::Set("0.5"));
        assert_eq!(keys[8].example, Example::Commented("0.5"));
        assert_eq!(keys[1].need, Need::Default("1.0"));
        assert_eq!(keys[2].need, Need::Default("\"map\""));
        assert_eq!(keys[3].need, Need::Optional("no limit"));
        assert_eq!(keys[4].need, Need::Default("1.2"));
        assert_eq!((p.density, ProbeDefaults::density()), (None, 1.2));
        assert_eq!(ProbeDefaults::efficiency(), 1.0);
        assert_eq!(keys[0].typical, Some((300.0, 40_000.0)));
        assert_eq!(keys[1].example, Example::Commented("0.9"));
    }
}
