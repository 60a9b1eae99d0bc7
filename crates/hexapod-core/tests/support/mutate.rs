//! Mutations of a TOML text for the parsers' fuzz tests (shared by the
//! crates' test binaries with `#[path]`): the kinds of damage a hand-edited
//! file or a hostile one has — lines lost, doubled or swapped, numbers
//! replaced by extremes, keys misspelt, the text cut short, stray bytes.

use proptest::prelude::*;

/// One edit of a text.
#[derive(Debug, Clone)]
pub enum Edit {
    /// Drop line `n` (modulo the line count).
    DeleteLine(usize),
    /// Write line `n` twice.
    DuplicateLine(usize),
    /// Swap lines `a` and `b`.
    SwapLines(usize, usize),
    /// Replace the `n`-th number with `value`.
    Number(usize, &'static str),
    /// Append `x` to the `n`-th key.
    MisspellKey(usize),
    /// Cut the text at this fraction of its length.
    Truncate(f64),
    /// Insert a character at this fraction of the text.
    Insert(f64, char),
}

/// Values a number may be replaced with.
pub const EXTREMES: [&str; 14] = [
    "0", "-0.0", "-1", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "1e9", "\"x\"", "[]",
    "true", "1e-9",
];

/// Edits, one to four of them.
pub fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let edit = prop_oneof![
        any::<usize>().prop_map(Edit::DeleteLine),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        (any::<usize>(), 0..EXTREMES.len()).prop_map(|(n, k)| Edit::Number(n, EXTREMES[k])),
        (any::<usize>(), 0..EXTREMES.len()).prop_map(|(n, k)| Edit::Number(n, EXTREMES[k])),
        any::<usize>().prop_map(Edit::MisspellKey),
        (0.0..1.0f64).prop_map(Edit::Truncate),
        (
            0.0..1.0f64,
            prop::sample::select(vec!['[', ']', '=', '"', '\n', '\u{0}', 'é', '#'])
        )
            .prop_map(|(f, c)| Edit::Insert(f, c)),
    ];
    prop::collection::vec(edit, 1..5)
}

fn numbers(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let start_ok = i == 0 || !bytes[i - 1].is_ascii_alphanumeric() && bytes[i - 1] != b'_';
        if start_ok
            && (bytes[i].is_ascii_digit()
                || (bytes[i] == b'-' && i + 1 < bytes.len() && bytes[i + 1].is_ascii_digit()))
        {
            let mut j = i + 1;
            while j < bytes.len() && (bytes[j].is_ascii_digit() || b".eE+-".contains(&bytes[j])) {
                j += 1;
            }
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// `text` with `edits` applied.
pub fn apply(text: &str, edits: &[Edit]) -> String {
    let mut s = text.to_string();
    for e in edits {
        let lines: Vec<&str> = s.lines().collect();
        let n = lines.len().max(1);
        s = match e {
            Edit::DeleteLine(k) => {
                let mut l = lines.clone();
                if !l.is_empty() {
                    l.remove(k % n);
                }
                l.join("\n")
            }
            Edit::DuplicateLine(k) => {
                let mut l = lines.clone();
                if !l.is_empty() {
                    let line = l[k % n];
                    l.insert(k % n, line);
                }
                l.join("\n")
            }
            Edit::SwapLines(a, b) => {
                let mut l = lines.clone();
                if !l.is_empty() {
                    l.swap(a % n, b % n);
                }
                l.join("\n")
            }
            Edit::Number(k, v) => {
                let spans = numbers(&s);
                if spans.is_empty() {
                    s.clone()
                } else {
                    let (a, b) = spans[k % spans.len()];
                    format!("{}{v}{}", &s[..a], &s[b..])
                }
            }
            Edit::MisspellKey(k) => {
                let keys: Vec<usize> = s.match_indices(" = ").map(|(i, _)| i).collect();
                if keys.is_empty() {
                    s.clone()
                } else {
                    let at = keys[k % keys.len()];
                    format!("{}x{}", &s[..at], &s[at..])
                }
            }
            Edit::Truncate(f) => {
                let mut at = (s.len() as f64 * f) as usize;
                while !s.is_char_boundary(at) {
                    at -= 1;
                }
                s[..at].to_string()
            }
            Edit::Insert(f, c) => {
                let mut at = (s.len() as f64 * f) as usize;
                while !s.is_char_boundary(at) {
                    at -= 1;
                }
                format!("{}{c}{}", &s[..at], &s[at..])
            }
        };
    }
    s
}

/// How many cases each fuzz test runs: `HEXAPOD_FUZZ_CASES`, default 300
/// (a few seconds; CI may ask for more).
pub fn cases() -> u32 {
    std::env::var("HEXAPOD_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
}
