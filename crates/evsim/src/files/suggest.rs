//! "Did you mean": the known name nearest to one a reader does not know (a misspelt key, a
//! cycle named short).

/// The name of `known` that `name` most likely meant: one it begins (the shortest such, first
/// in `known`'s order: `wltc` → `wltc3b`), else the most similar by Jaro-Winkler if similar
/// enough (0.8: `mas_kg` → `mass_kg`, not `udds` → `us06`).
pub fn nearest<'a>(
    name: &str,
    known: impl IntoIterator<Item = &'a str> + Clone,
) -> Option<&'a str> {
    let name = name.trim();
    if name.is_empty() {
        return None;
    }
    let prefixed = known
        .clone()
        .into_iter()
        .filter(|k| k.len() > name.len() && k.starts_with(name))
        .min_by_key(|k| k.len());
    if prefixed.is_some() {
        return prefixed;
    }
    known
        .into_iter()
        .map(|k| (strsim::jaro_winkler(name, k), k))
        .filter(|(s, k)| *s >= 0.8 && *k != name)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| k)
}

/// The suggestion for a parser's "unknown field `x`, expected one of `a`, `b`" message (serde's
/// words), as a sentence to append; `None` for any other message or no near name.
pub fn for_unknown_field(message: &str) -> Option<String> {
    let rest = message.split_once("unknown field `")?.1;
    let (field, rest) = rest.split_once('`')?;
    let expected = rest.split_once("expected ")?.1;
    let expected = expected.split('\n').next().unwrap_or(expected);
    let names: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    nearest(field, names.iter().copied()).map(|n| format!("did you mean `{n}`?"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_or_misspelt_name_finds_the_one_meant_and_a_far_one_none() {
        let cycles = ["udds", "hwfet", "us06", "wltc3b", "wltc3b-low", "wltc3a"];
        assert_eq!(nearest("wltc", cycles), Some("wltc3b"));
        assert_eq!(nearest("hwy", cycles), None);
        assert_eq!(nearest("hwfte", cycles), Some("hwfet"));
        assert_eq!(nearest("uds", cycles), Some("udds"));
        assert_eq!(nearest("zzzz", cycles), None);
        assert_eq!(nearest("", cycles), None);
        let keys = [
            "mass_kg",
            "rotating_inertia_kg_m2",
            "tyre_friction_coefficient",
        ];
        assert_eq!(nearest("mas_kg", keys), Some("mass_kg"));
        assert_eq!(nearest("mass_lb", keys), Some("mass_kg"));
    }

    #[test]
    fn serdes_unknown_field_message_gets_its_nearest_name() {
        let m = "unknown field `mas_kg`, expected one of `mass_kg`, `rotating_inertia_kg_m2`\nin `body`";
        assert_eq!(
            for_unknown_field(m).as_deref(),
            Some("did you mean `mass_kg`?")
        );
        let one = "unknown field `powertrian`, expected `powertrain`";
        assert_eq!(
            for_unknown_field(one).as_deref(),
            Some("did you mean `powertrain`?")
        );
        assert_eq!(
            for_unknown_field("invalid type: string \"x\", expected f64"),
            None
        );
        assert_eq!(
            for_unknown_field("unknown field `q`, expected `mass_kg`"),
            None
        );
    }
}
