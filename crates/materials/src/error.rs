//! What can go wrong when choosing, configuring or rendering a material.

use worley_shade::ShadeError;

/// A material that does not exist, a bad parameter, or an impossible image.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MaterialError {
    /// No material has this name.
    #[error("no material is called `{name}`{}; `worley list` shows them all", suggest(suggestion))]
    Unknown {
        /// What was asked for.
        name: String,
        /// The closest existing name, if one is close.
        suggestion: Option<String>,
    },
    /// The material has no parameter of this name.
    #[error(
        "`{material}` has no parameter `{name}`{}; `worley params {material}` lists them",
        suggest(suggestion)
    )]
    UnknownParam {
        /// The material.
        material: String,
        /// What was asked for.
        name: String,
        /// The closest existing name, if one is close.
        suggestion: Option<String>,
    },
    /// A value that cannot be parsed or is outside the parameter's range.
    #[error("`{name}` {problem}")]
    BadValue {
        /// The parameter.
        name: String,
        /// What is wrong, with the allowed range.
        problem: String,
    },
    /// Uniform values that belong to another program.
    #[error("these parameter values are not those of `{material}`")]
    Values {
        /// The material.
        material: &'static str,
    },
    /// An image with no pixels or too many.
    #[error("an image must be 1 to 16384 pixels on each side, not {width}x{height}")]
    Size {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// An error from the shading layer.
    #[error(transparent)]
    Shade(#[from] ShadeError),
}

fn suggest(s: &Option<String>) -> String {
    s.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default()
}

/// The name in `names` closest to `name` by edit distance, if it is close enough to be a typo.
#[must_use]
pub fn closest<'a>(name: &str, names: impl IntoIterator<Item = &'a str>) -> Option<String> {
    names
        .into_iter()
        .map(|n| (edit_distance(name, n), n))
        .filter(|&(d, n)| d <= (n.len().max(name.len()) / 3).max(2))
        .min()
        .map(|(_, n)| n.to_string())
}

/// Levenshtein distance over chars.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}
