//! Simulated users ("teachers") that answer queries from a hidden w_true (Sec. VI, "Metric").

use crate::query::Query;
use crate::reward::{Answer, Weights, dot, likelihood::logistic};
use crate::rng::Stream;
use crate::world::World;
use std::fmt;

/// A simulated user.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Teacher {
    /// The ideal user of the paper: A iff w_true·ψ ≥ 0.
    Ideal,
    /// The ideal answer, flipped with probability P (the original oracle's 1 − P noise).
    Flip(f64),
    /// A with probability σ(B · w_true·(Φ_A − Φ_B)), on the unclipped feature difference.
    Boltzmann(f64),
}

impl Teacher {
    /// Parse `ideal`, `flip:P` (0 ≤ P ≤ 1) or `boltzmann:B` (B > 0).
    pub fn parse(s: &str) -> Result<Self, String> {
        let (kind, arg) = match s.split_once(':') {
            Some((k, a)) => (k, Some(a)),
            None => (s, None),
        };
        let number = |a: Option<&str>| -> Result<f64, String> {
            let a = a.ok_or_else(|| format!("`{kind}` needs a value, as in `{kind}:0.1`"))?;
            a.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("`{a}` is not a number"))
        };
        match kind {
            "ideal" if arg.is_none() => Ok(Teacher::Ideal),
            "flip" => {
                let p = number(arg)?;
                if (0.0..=1.0).contains(&p) {
                    Ok(Teacher::Flip(p))
                } else {
                    Err(format!("flip probability {p} is outside [0, 1]"))
                }
            }
            "boltzmann" => {
                let b = number(arg)?;
                if b > 0.0 {
                    Ok(Teacher::Boltzmann(b))
                } else {
                    Err(format!("boltzmann rationality {b} must be > 0"))
                }
            }
            _ => Err(format!(
                "unknown teacher `{s}`: expected ideal, flip:P or boltzmann:B"
            )),
        }
    }

    /// The teacher's answer to `query`.
    pub fn answer(
        &self,
        world: &World,
        w_true: &Weights,
        query: &Query,
        rng: &mut Stream,
    ) -> Answer {
        let ideal = if dot(w_true, &query.psi) >= 0.0 {
            Answer::A
        } else {
            Answer::B
        };
        match *self {
            Teacher::Ideal => ideal,
            Teacher::Flip(p) => {
                if rng.bernoulli(p) {
                    flip(ideal)
                } else {
                    ideal
                }
            }
            Teacher::Boltzmann(beta) => {
                let diff = query
                    .query_vars()
                    .map(|v| v.raw_difference(world))
                    .unwrap_or(query.psi);
                if rng.bernoulli(logistic(beta * dot(w_true, &diff))) {
                    Answer::A
                } else {
                    Answer::B
                }
            }
        }
    }
}

fn flip(a: Answer) -> Answer {
    match a {
        Answer::A => Answer::B,
        Answer::B => Answer::A,
    }
}

impl fmt::Display for Teacher {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Teacher::Ideal => write!(f, "ideal"),
            Teacher::Flip(p) => write!(f, "flip:{p}"),
            Teacher::Boltzmann(b) => write!(f, "boltzmann:{b}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Purpose;

    #[test]
    fn parsing() {
        assert_eq!(Teacher::parse("ideal"), Ok(Teacher::Ideal));
        assert_eq!(Teacher::parse("flip:0.1"), Ok(Teacher::Flip(0.1)));
        assert_eq!(Teacher::parse("boltzmann:20"), Ok(Teacher::Boltzmann(20.0)));
        for bad in [
            "",
            "flip",
            "flip:2",
            "flip:x",
            "boltzmann:-1",
            "ideal:3",
            "oracle",
        ] {
            assert!(Teacher::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn flip_rate() {
        let world = World::default();
        let q = Query {
            vars: vec![0.0; 38],
            psi: [0.0, 0.0, 0.0, 0.5, 0.0],
            objective: 0.0,
            generator: "test".into(),
        };
        let w = [0.0, 0.0, 0.0, 1.0, 0.0];
        let t = Teacher::Flip(0.25);
        let flips = (0..4000)
            .filter(|k| {
                t.answer(&world, &w, &q, &mut Stream::new(1, Purpose::Teacher, *k)) == Answer::B
            })
            .count();
        assert!((flips as f64 / 4000.0 - 0.25).abs() < 0.03, "{flips}");
        assert_eq!(
            Teacher::Ideal.answer(&world, &w, &q, &mut Stream::new(1, Purpose::Teacher, 0)),
            Answer::A
        );
    }
}
