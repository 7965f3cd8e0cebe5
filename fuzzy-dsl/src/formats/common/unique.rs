//! Unique term names: MATLAB and fuzzylite accept a variable with two terms of one name,
//! the engine does not, so the importers rename the later ones.

/// `names` with each later duplicate renamed `NAME_2`, `NAME_3`, ...: the first suffix
/// that neither an earlier (possibly renamed) term nor any term of the list has.
/// `renamed(idx, new_name, first_idx)` is called for each renamed term, in order, with
/// the index of the first term of its name.
pub(crate) fn unique_names(
    names: &[&str],
    mut renamed: impl FnMut(usize, &str, usize),
) -> Vec<String> {
    let mut unique: Vec<String> = Vec::with_capacity(names.len());
    for (idx, &name) in names.iter().enumerate() {
        let mut new_name = name.to_owned();
        if unique.contains(&new_name) {
            let mut k = 2;
            while unique.contains(&format!("{name}_{k}"))
                || names.iter().any(|n| *n == format!("{name}_{k}"))
            {
                k += 1;
            }
            new_name = format!("{name}_{k}");
            let first = names
                .iter()
                .position(|n| *n == name)
                .expect("a duplicate has a first");
            renamed(idx, &new_name, first);
        }
        unique.push(new_name);
    }
    unique
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn later_duplicates_take_the_first_free_suffix() {
        let mut renamed = Vec::new();
        let names = unique_names(&["a", "b", "a", "a_2", "a"], |idx, name, first| {
            renamed.push((idx, name.to_owned(), first));
        });
        assert_eq!(names, ["a", "b", "a_3", "a_2", "a_4"]);
        assert_eq!(
            renamed,
            [(2, "a_3".to_owned(), 0), (4, "a_4".to_owned(), 0)]
        );
    }
}
