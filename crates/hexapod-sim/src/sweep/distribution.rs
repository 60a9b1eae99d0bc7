//! The distributions a sweep draws a plant parameter from.

use rand::{Rng, RngExt};
use rand_distr::StandardNormal;
use serde::Deserialize;

/// How one parameter is drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform on `[lo, hi]`.
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// Normal with mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (> 0).
        sd: f64,
    },
    /// `exp` of a uniform on `[ln lo, ln hi]` (both > 0): as likely to halve
    /// as to double.
    LogUniform {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// One of these, each as likely.
    Values(Vec<f64>),
}

/// A distribution as the file gives it: exactly one of the keys.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DistributionFile {
    pub uniform: Option<Vec<f64>>,
    pub normal: Option<Vec<f64>>,
    pub log_uniform: Option<Vec<f64>>,
    pub values: Option<Vec<f64>>,
}

impl DistributionFile {
    /// The distribution, or what is wrong with it in words.
    pub(crate) fn build(&self) -> Result<Distribution, String> {
        let given: Vec<&str> = [
            ("uniform", self.uniform.is_some()),
            ("normal", self.normal.is_some()),
            ("log_uniform", self.log_uniform.is_some()),
            ("values", self.values.is_some()),
        ]
        .iter()
        .filter(|(_, g)| *g)
        .map(|(n, _)| *n)
        .collect();
        if given.len() != 1 {
            return Err(format!(
                "exactly one of `uniform = [lo, hi]`, `normal = [mean, sd]`, `log_uniform = [lo, hi]`, `values = [...]`; got {}",
                if given.is_empty() { "none".to_string() } else { given.join(" and ") }
            ));
        }
        let pair = |name: &str, v: &[f64]| -> Result<(f64, f64), String> {
            match v {
                [a, b] if a.is_finite() && b.is_finite() => Ok((*a, *b)),
                [_, _] => Err(format!("`{name}`: finite numbers")),
                _ => Err(format!("`{name}`: expected 2 numbers, got {}", v.len())),
            }
        };
        if let Some(v) = &self.uniform {
            let (lo, hi) = pair("uniform", v)?;
            if lo > hi {
                return Err(format!("`uniform = [{lo}, {hi}]`: lo ≤ hi"));
            }
            return Ok(Distribution::Uniform { lo, hi });
        }
        if let Some(v) = &self.normal {
            let (mean, sd) = pair("normal", v)?;
            if sd <= 0.0 {
                return Err(format!(
                    "`normal = [{mean}, {sd}]`: a standard deviation > 0"
                ));
            }
            return Ok(Distribution::Normal { mean, sd });
        }
        if let Some(v) = &self.log_uniform {
            let (lo, hi) = pair("log_uniform", v)?;
            if !(lo > 0.0 && lo <= hi) {
                return Err(format!("`log_uniform = [{lo}, {hi}]`: 0 < lo ≤ hi"));
            }
            return Ok(Distribution::LogUniform { lo, hi });
        }
        let v = self.values.as_deref().unwrap_or_default();
        if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
            return Err("`values`: at least one number, all finite".to_string());
        }
        Ok(Distribution::Values(v.to_vec()))
    }
}

impl Distribution {
    /// One value from `rng`.
    pub fn sample(&self, rng: &mut impl Rng) -> f64 {
        match self {
            Distribution::Uniform { lo, hi } => lo + (hi - lo) * rng.random::<f64>(),
            Distribution::Normal { mean, sd } => {
                let n: f64 = rng.sample(StandardNormal);
                mean + sd * n
            }
            Distribution::LogUniform { lo, hi } => {
                (lo.ln() + (hi.ln() - lo.ln()) * rng.random::<f64>()).exp()
            }
            Distribution::Values(v) => v[rng.random_range(0..v.len())],
        }
    }

    /// Values the scenario must accept for the sweep to make sense: the
    /// ends of a range, the mean of a normal, every listed value.
    pub fn probes(&self) -> Vec<f64> {
        match self {
            Distribution::Uniform { lo, hi } | Distribution::LogUniform { lo, hi } => {
                vec![*lo, *hi]
            }
            Distribution::Normal { mean, .. } => vec![*mean],
            Distribution::Values(v) => v.clone(),
        }
    }

    /// In words, for pages.
    pub fn describe(&self) -> String {
        match self {
            Distribution::Uniform { lo, hi } => format!("uniform on [{lo}, {hi}]"),
            Distribution::Normal { mean, sd } => format!("normal, mean {mean}, sd {sd}"),
            Distribution::LogUniform { lo, hi } => format!("log-uniform on [{lo}, {hi}]"),
            Distribution::Values(v) => format!(
                "one of {}",
                v.iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::SeedableRng;

    /// Each draws inside its support with the mean it should have.
    #[test]
    fn samples_have_their_support_and_mean() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 20_000;
        let mean = |d: &Distribution, rng: &mut ChaCha8Rng| {
            (0..n).map(|_| d.sample(rng)).sum::<f64>() / n as f64
        };
        let u = Distribution::Uniform { lo: 2.0, hi: 4.0 };
        assert!((mean(&u, &mut rng) - 3.0).abs() < 0.02);
        let g = Distribution::Normal {
            mean: -1.0,
            sd: 0.5,
        };
        assert!((mean(&g, &mut rng) + 1.0).abs() < 0.02);
        // log-uniform on [0.5, 2]: mean (2 − 0.5)/ln 4
        let l = Distribution::LogUniform { lo: 0.5, hi: 2.0 };
        assert!((mean(&l, &mut rng) - 1.5 / 4f64.ln()).abs() < 0.01);
        for _ in 0..1000 {
            let x = l.sample(&mut rng);
            assert!((0.5..=2.0).contains(&x));
        }
        let v = Distribution::Values(vec![1.0, 5.0]);
        assert!((mean(&v, &mut rng) - 3.0).abs() < 0.1);
    }

    #[test]
    fn bad_distributions_say_what_they_need() {
        let f = |u: Option<Vec<f64>>, n: Option<Vec<f64>>| DistributionFile {
            uniform: u,
            normal: n,
            log_uniform: None,
            values: None,
        };
        assert!(f(None, None).build().unwrap_err().contains("got none"));
        assert!(f(Some(vec![1.0, 2.0]), Some(vec![0.0, 1.0]))
            .build()
            .unwrap_err()
            .contains("uniform and normal"));
        assert!(f(Some(vec![1.0]), None)
            .build()
            .unwrap_err()
            .contains("expected 2 numbers, got 1"));
        assert!(f(Some(vec![3.0, 2.0]), None)
            .build()
            .unwrap_err()
            .contains("lo ≤ hi"));
        assert!(f(None, Some(vec![0.0, -1.0]))
            .build()
            .unwrap_err()
            .contains("> 0"));
    }
}
