//! Thousands of random JSON lines — right keys with wrong shapes, extreme
//! numbers, nesting, garbage bytes — through every batch command: no panic,
//! one output line per input line, each a JSON object with a result or an
//! error, never a `null`. `HEXAPOD_FUZZ_CASES` sets the lines per command
//! (default 3000). Lines that once failed are kept in
//! `tests/data/fuzz/batch.jsonl` and sent first.

use std::io::Write;
use std::process::{Command, Stdio};

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

const KEYS: [&str; 12] = [
    "position",
    "quaternion",
    "rpy",
    "joints",
    "guess",
    "forces",
    "velocity",
    "angular_velocity",
    "linear_acceleration",
    "angular_acceleration",
    "lengths",
    "x",
];

const NUMBERS: [&str; 12] = [
    "0", "-0.0", "1", "-1", "1.05", "1e308", "-1e308", "1e-320", "1e30", "0.3", "12", "-7.5",
];

fn value(rng: &mut ChaCha8Rng, depth: u32) -> String {
    match rng.random_range(0..10) {
        0..=5 => {
            let n = rng.random_range(0..8);
            let items: Vec<String> = (0..n)
                .map(|_| {
                    if rng.random_range(0..10) == 0 {
                        "\"a\"".to_string()
                    } else {
                        NUMBERS[rng.random_range(0..NUMBERS.len())].to_string()
                    }
                })
                .collect();
            format!("[{}]", items.join(","))
        }
        6 => NUMBERS[rng.random_range(0..NUMBERS.len())].to_string(),
        7 => "null".to_string(),
        8 if depth < 2 => object(rng, depth + 1),
        _ => "\"text\"".to_string(),
    }
}

fn object(rng: &mut ChaCha8Rng, depth: u32) -> String {
    let n = rng.random_range(0..6);
    let fields: Vec<String> = (0..n)
        .map(|_| {
            format!(
                "\"{}\":{}",
                KEYS[rng.random_range(0..KEYS.len())],
                value(rng, depth)
            )
        })
        .collect();
    format!("{{{}}}", fields.join(","))
}

fn line(rng: &mut ChaCha8Rng) -> Vec<u8> {
    match rng.random_range(0..20) {
        0 => (0..rng.random_range(1..30))
            .map(|_| rng.random::<u8>())
            .filter(|b| *b != b'\n')
            .collect(),
        1 => value(rng, 0).into_bytes(),
        _ => object(rng, 0).into_bytes(),
    }
}

#[test]
fn random_batch_lines_never_panic_and_each_gets_an_answer() {
    let root = env!("CARGO_MANIFEST_DIR");
    let cases: usize = std::env::var("HEXAPOD_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000);
    let kept = std::fs::read(format!("{root}/tests/data/fuzz/batch.jsonl")).unwrap_or_default();
    for (k, args) in [
        vec!["ik"],
        vec!["fk"],
        vec!["fk", "--cold"],
        vec!["dynamics", "forward"],
        vec!["dynamics", "inverse"],
        vec!["dynamics", "inverse", "--no-friction"],
    ]
    .into_iter()
    .enumerate()
    {
        for model in ["flight-sim-6-3", "hexaglide"] {
            let mut rng = ChaCha8Rng::seed_from_u64(k as u64 * 7 + model.len() as u64);
            let mut input = kept.clone();
            for _ in 0..cases {
                input.extend(line(&mut rng));
                input.push(b'\n');
            }
            let expected = input
                .split(|b| *b == b'\n')
                .filter(|l| !String::from_utf8_lossy(l).trim().is_empty())
                .count();
            let model_path = format!("{root}/../../models/{model}.toml");
            let mut child = Command::new(env!("CARGO_BIN_EXE_hexapod"))
                .args(&args)
                .arg(&model_path)
                .stdin(Stdio::piped())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            let mut stdin = child.stdin.take().unwrap();
            let writer = std::thread::spawn(move || stdin.write_all(&input).unwrap());
            let out = child.wait_with_output().unwrap();
            writer.join().unwrap();
            let what = format!("{args:?} on {model}");
            assert!(
                matches!(out.status.code(), Some(0) | Some(1)),
                "{what}: status {:?}, {}",
                out.status,
                String::from_utf8_lossy(&out.stderr)
            );
            let text = String::from_utf8(out.stdout).unwrap();
            let lines: Vec<&str> = text.lines().collect();
            assert_eq!(lines.len(), expected, "{what}");
            for l in lines {
                let v: serde_json::Value = serde_json::from_str(l).unwrap();
                assert!(v.is_object(), "{what}: {l}");
                // a result holds numbers, never a null in their place
                assert!(
                    v.get("error").is_some() || !l.contains("null"),
                    "{what}: {l}"
                );
            }
        }
    }
}
