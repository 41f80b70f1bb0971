//! Simulated users ("teachers"): the paper's, which answer from a hidden w_true (Sec. VI,
//! "Metric"); [`persona`]s, which judge the picture; and external programs ([`exec`]), which
//! speak the JSON Lines [`protocol`]. [`Teaching`] is a teacher at work in one run.
//!
//! ```
//! use drivepref::teacher::{Taste, Teacher};
//! assert_eq!(Teacher::parse("flip:0.1"), Ok(Teacher::Flip(0.1)));
//! assert!(matches!(Teacher::parse("persona:smooth"), Ok(Teacher::Persona(_))));
//! assert_eq!(Taste::ALL.len(), 10);
//! ```

pub mod best_reward;
pub mod ceiling;
pub mod exec;
pub mod persona;
pub mod protocol;
pub mod seen;
pub mod settings;
mod teaching;

pub use persona::{Persona, Rule, Taste};
pub use seen::Seen;
pub use teaching::{TeacherError, Teaching, TeachingPlan};

use crate::query::Query;
use crate::reward::{Answer, Weights, dot, likelihood::logistic};
use crate::rng::Stream;
use crate::world::World;
use std::fmt;

/// A simulated user.
#[derive(Clone, Debug, PartialEq)]
pub enum Teacher {
    /// The ideal user of the paper: A iff w_true·ψ ≥ 0.
    Ideal,
    /// The ideal answer, flipped with probability P (the original oracle's 1 − P noise).
    Flip(f64),
    /// A with probability σ(B · w_true·(Φ_A − Φ_B)), on the unclipped feature difference; with a
    /// tie threshold T > 0 (`boltzmann:B:T`), "about equal" whenever |w_true·(Φ_A − Φ_B)| < T.
    Boltzmann(f64, f64),
    /// A simulated person who judges what can be seen (`persona:NAME` or `persona:NAME:NOISE`).
    Persona(Persona),
    /// An external program, started with `sh -c CMD`, speaking the JSON Lines protocol.
    Exec(String),
}

impl Teacher {
    /// Parse `ideal`, `flip:P` (0 ≤ P ≤ 1), `boltzmann:B` (B > 0), `boltzmann:B:T` (T ≥ 0),
    /// `persona:NAME[:NOISE]` (0 ≤ NOISE ≤ 1) or `exec:CMD`.
    pub fn parse(s: &str) -> Result<Self, String> {
        if let Some(cmd) = s.strip_prefix("exec:") {
            if cmd.trim().is_empty() {
                return Err(
                    "`exec:` needs a command, as in `exec:python3 examples/teacher.py`".into(),
                );
            }
            return Ok(Teacher::Exec(cmd.to_string()));
        }
        if let Some(rest) = s.strip_prefix("persona:") {
            let (name, noise) = match rest.split_once(':') {
                Some((n, x)) => (n, Some(x)),
                None => (rest, None),
            };
            let names = Taste::ALL.map(Taste::name).join(", ");
            let taste = Taste::parse(name)
                .ok_or_else(|| format!("unknown persona `{name}`: expected one of {names}"))?;
            let noise = match noise {
                None => persona::DEFAULT_NOISE,
                Some(x) => x
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|x| (0.0..=1.0).contains(x))
                    .ok_or_else(|| format!("persona noise `{x}` is not a number in [0, 1]"))?,
            };
            return Ok(Teacher::Persona(Persona { taste, noise }));
        }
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
                let (b, t) = match arg.and_then(|a| a.split_once(':')) {
                    Some((b, t)) => (number(Some(b))?, number(Some(t))?),
                    None => (number(arg)?, 0.0),
                };
                if b <= 0.0 {
                    Err(format!("boltzmann rationality {b} must be > 0"))
                } else if t < 0.0 {
                    Err(format!("boltzmann tie threshold {t} must be ≥ 0"))
                } else {
                    Ok(Teacher::Boltzmann(b, t))
                }
            }
            _ => Err(format!(
                "unknown teacher `{s}`: expected ideal, flip:P, boltzmann:B, persona:NAME or \
                 exec:CMD"
            )),
        }
    }

    /// Whether the teacher must see trajectories (it cannot answer feature-space queries).
    pub fn needs_trajectories(&self) -> bool {
        matches!(self, Teacher::Persona(_) | Teacher::Exec(_))
    }

    /// The answer of an in-process teacher to `query` (an external one is asked through
    /// [`Teaching`]; here it gets the ideal answer). A persona judges the two trajectories it
    /// sees; with no trajectories (a feature-space query) it cannot, and says "skip".
    pub fn answer(
        &self,
        world: &World,
        w_true: &Weights,
        query: &Query,
        rng: &mut Stream,
    ) -> Answer {
        let ideal = ideal_answer(w_true, &query.psi);
        match *self {
            Teacher::Persona(p) if query.query_vars().is_some() => {
                let t = query.trajectories(world);
                let a = Seen::watch(&world.road, &t.a.states, &t.other.states);
                let b = Seen::watch(&world.road, &t.b.states, &t.other.states);
                p.compare(&a, &b, rng)
            }
            Teacher::Persona(_) => Answer::Skip,
            Teacher::Exec(_) => ideal,
            Teacher::Ideal => ideal,
            Teacher::Flip(p) => {
                if rng.bernoulli(p) {
                    ideal.flipped()
                } else {
                    ideal
                }
            }
            Teacher::Boltzmann(beta, tie) => {
                let diff = query
                    .query_vars()
                    .map(|v| v.raw_difference(world))
                    .unwrap_or(query.psi);
                let r = dot(w_true, &diff);
                if r.abs() < tie {
                    return Answer::Equal;
                }
                if rng.bernoulli(logistic(beta * r)) {
                    Answer::A
                } else {
                    Answer::B
                }
            }
        }
    }
}

/// The ideal user's answer to a query with feature difference ψ: A iff w_true·ψ ≥ 0.
pub fn ideal_answer(w_true: &Weights, psi: &Weights) -> Answer {
    if dot(w_true, psi) >= 0.0 {
        Answer::A
    } else {
        Answer::B
    }
}

impl fmt::Display for Teacher {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Teacher::Ideal => write!(f, "ideal"),
            Teacher::Flip(p) => write!(f, "flip:{p}"),
            Teacher::Boltzmann(b, t) if *t > 0.0 => write!(f, "boltzmann:{b}:{t}"),
            Teacher::Boltzmann(b, _) => write!(f, "boltzmann:{b}"),
            Teacher::Persona(p) => write!(f, "{p}"),
            Teacher::Exec(cmd) => write!(f, "exec:{cmd}"),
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
        assert_eq!(
            Teacher::parse("boltzmann:20"),
            Ok(Teacher::Boltzmann(20.0, 0.0))
        );
        assert_eq!(
            Teacher::parse("boltzmann:20:0.05"),
            Ok(Teacher::Boltzmann(20.0, 0.05))
        );
        assert_eq!(
            Teacher::Boltzmann(20.0, 0.05).to_string(),
            "boltzmann:20:0.05"
        );
        for bad in [
            "",
            "flip",
            "flip:2",
            "flip:x",
            "boltzmann:-1",
            "boltzmann:3:-1",
            "boltzmann:3:x",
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
            psi: [0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            objective: 0.0,
            generator: "test".into(),
        };
        let w = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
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
        // A feature-space query (no trajectories): w_true·ψ = 0.5, so under a tie threshold of
        // 0.6 it is "about equal", under 0.4 it is not.
        let q = Query {
            vars: Vec::new(),
            ..q
        };
        let mut rng = Stream::new(1, Purpose::Teacher, 0);
        let tie = Teacher::Boltzmann(20.0, 0.6).answer(&world, &w, &q, &mut rng);
        assert_eq!(tie, Answer::Equal);
        let no_tie = Teacher::Boltzmann(20.0, 0.4).answer(&world, &w, &q, &mut rng);
        assert_ne!(no_tie, Answer::Equal);
    }
}
