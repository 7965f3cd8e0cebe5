//! Tables of names for the engine's enums (norms, defuzzifiers, reducers, settings): one
//! table per format serves reading, writing and the lists of names in messages.

/// The names of the values of `T`: each entry's first name is canonical (written, and
/// listed in messages), the others are aliases that read as well.
pub(crate) type Names<T> = [(&'static [&'static str], T)];

/// The value `word` names, spelled exactly.
pub(crate) fn lookup<T: Copy>(table: &Names<T>, word: &str) -> Option<T> {
    table
        .iter()
        .find(|(names, _)| names.contains(&word))
        .map(|(_, value)| *value)
}

/// The value `word` names, in any ASCII case (for formats whose keywords are
/// case-insensitive).
pub(crate) fn lookup_ignore_case<T: Copy>(table: &Names<T>, word: &str) -> Option<T> {
    table
        .iter()
        .find(|(names, _)| names.iter().any(|name| name.eq_ignore_ascii_case(word)))
        .map(|(_, value)| *value)
}

/// The canonical name of `value`, if the table has it.
pub(crate) fn name_of<T: PartialEq>(table: &Names<T>, value: T) -> Option<&'static str> {
    table
        .iter()
        .find(|(_, v)| *v == value)
        .map(|(names, _)| names[0])
}

/// The canonical names, in table order.
pub(crate) fn canonical<T>(table: &Names<T>) -> impl Iterator<Item = &'static str> + '_ {
    table.iter().map(|(names, _)| names[0])
}

/// Every name, aliases included, in table order.
pub(crate) fn all_names<T>(table: &Names<T>) -> impl Iterator<Item = &'static str> + '_ {
    table.iter().flat_map(|(names, _)| names.iter().copied())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &Names<u8> = &[(&["one", "uno"], 1), (&["two"], 2)];

    #[test]
    fn names_read_both_ways() {
        assert_eq!(lookup(TABLE, "uno"), Some(1));
        assert_eq!(lookup(TABLE, "Uno"), None);
        assert_eq!(lookup_ignore_case(TABLE, "UNO"), Some(1));
        assert_eq!(name_of(TABLE, 1), Some("one"));
        assert_eq!(name_of(TABLE, 3), None);
        assert_eq!(canonical(TABLE).collect::<Vec<_>>(), ["one", "two"]);
        assert_eq!(all_names(TABLE).collect::<Vec<_>>(), ["one", "uno", "two"]);
    }
}
