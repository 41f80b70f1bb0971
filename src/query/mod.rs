//! Query generation: the paper's active synthesis (Sec. IV) and its two baselines (Sec. VI).
//!
//! ```
//! use drivepref::query::{Acquisition, Method};
//! assert_eq!(Method::named("synthesis"), Ok(Method::Active));
//! assert!(Method::named("passive").unwrap_err().starts_with("unknown method `passive`"));
//! assert_eq!(Acquisition::named("volume"), Ok(Acquisition::Volume));
//! ```

pub mod discrete;
pub mod feature_space;
pub mod non_active;
pub mod objective;
pub mod plausible;
pub mod settings;
pub mod synthesis;

use crate::optim;
use crate::reward::{AnswerModel, Samples, Weights};
use crate::rng::Stream;
use crate::world::{Bounds, Control, HORIZON, QUERY_DIM, QueryVars, Scenario, Trajectory, World};

use serde::{Deserialize, Serialize};
pub use synthesis::DEGENERATE_PSI;

pub use discrete::NonSynthesis;
pub use non_active::NonActive;
pub use objective::{Acquisition, expectation, information_gain, volume_removal};
pub use synthesis::ActiveSynthesis;

/// A query: a scenario and two human control sequences, with its feature difference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Query {
    /// All 38 query variables, in [`QueryVars`] order.
    pub vars: Vec<f64>,
    /// ψ = Φ(A) − Φ(B), clipped to norm ≤ 1 (the φ of eq. 7 used by the update).
    #[serde(with = "crate::reward::wire")]
    pub psi: Weights,
    /// The acquisition value of this query (volume removal, eq. 9, or information in bits)
    /// under the samples it was made for.
    pub objective: f64,
    /// The generator that made it.
    pub generator: String,
}

impl Query {
    /// Build from query variables (computing ψ).
    pub fn new(world: &World, vars: &QueryVars<f64>, objective: f64, generator: &str) -> Self {
        Query {
            vars: vars.values.to_vec(),
            psi: vars.psi(world),
            objective,
            generator: generator.to_string(),
        }
    }

    /// The variables as a fixed-size value (None if the vector has the wrong length).
    pub fn query_vars(&self) -> Option<QueryVars<f64>> {
        let values: [f64; QUERY_DIM] = self.vars.as_slice().try_into().ok()?;
        Some(QueryVars { values })
    }

    fn parts(&self) -> QueryVars<f64> {
        self.query_vars().unwrap_or(QueryVars {
            values: [0.0; QUERY_DIM],
        })
    }

    /// The shared scenario τ.
    pub fn scenario(&self) -> Scenario {
        self.parts().scenario()
    }

    /// The human controls of A.
    pub fn controls_a(&self) -> [Control<f64>; HORIZON] {
        self.parts().controls_a()
    }

    /// The human controls of B.
    pub fn controls_b(&self) -> [Control<f64>; HORIZON] {
        self.parts().controls_b()
    }

    /// The rollouts a person is shown: the other car's, A's and B's.
    pub fn trajectories(&self, world: &World) -> Shown {
        let scenario = self.scenario();
        Shown {
            other: scenario.other_trajectory(world),
            a: scenario.human_trajectory(world, &self.controls_a()),
            b: scenario.human_trajectory(world, &self.controls_b()),
        }
    }
}

/// The three trajectories of a query.
#[derive(Clone, Debug, PartialEq)]
pub struct Shown {
    pub other: Trajectory,
    pub a: Trajectory,
    pub b: Trajectory,
}

/// What a generator may look at.
pub struct Context<'a> {
    pub world: &'a World,
    pub bounds: &'a Bounds,
    /// Samples of the current posterior.
    pub samples: &'a Samples,
    /// The answer model, which the acquisition shares with the posterior.
    pub model: AnswerModel,
    pub acquisition: Acquisition,
    /// Answers so far (0: the posterior is the prior).
    pub answers: usize,
}

impl Context<'_> {
    /// The acquisition value of a query with feature difference ψ, and its gradient in ψ.
    pub fn score(&self, psi: &Weights) -> (f64, Weights) {
        self.acquisition.evaluate(self.samples, &self.model, psi)
    }

    /// The acquisition value alone ([`Acquisition::value`]: the same bits as `score`'s).
    pub fn value(&self, psi: &Weights) -> f64 {
        self.acquisition.value(self.samples, &self.model, psi)
    }
}

/// A way of choosing the next query.
pub trait QueryGenerator: Send {
    /// The method's name, as given to `--method`.
    fn name(&self) -> &'static str;
    /// The next query, using only `rng` for randomness.
    fn generate(&mut self, ctx: &Context<'_>, rng: &mut Stream) -> Query;
}

/// The query-generation methods of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Active synthesis (Alg. 1).
    Active,
    /// Random scenario, A and B optimal for two posterior samples.
    NonActive,
    /// Best of a fixed random set of query pairs.
    NonSynthesis,
    /// The best pair of drives that rewards the posterior still believes in would drive
    /// ([`plausible`]).
    Plausible,
}

impl Method {
    pub const ALL: [Method; 4] = [
        Method::Active,
        Method::NonActive,
        Method::NonSynthesis,
        Method::Plausible,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::Active => "active",
            Method::NonActive => "non-active",
            Method::NonSynthesis => "non-synthesis",
            Method::Plausible => "plausible",
        }
    }

    /// A method by name; `synthesis` is another name of `active` (the paper's active synthesis).
    pub fn parse(s: &str) -> Option<Self> {
        if s == "synthesis" {
            return Some(Method::Active);
        }
        Self::ALL.into_iter().find(|m| m.name() == s)
    }

    /// A method by name, or the message every face reports for an unknown one.
    pub fn named(s: &str) -> Result<Self, String> {
        Self::parse(s).ok_or_else(|| {
            format!(
                "unknown method `{s}`: expected plausible, active (or synthesis), non-active or non-synthesis"
            )
        })
    }
}

/// What a query is made of.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum QuerySpace {
    /// A scenario and two feasible trajectories (the paper's method and baselines).
    #[default]
    Trajectories,
    /// A unit feature difference ψ chosen directly: the thought experiment of Sec. VI.
    Features,
}

impl QuerySpace {
    pub fn name(self) -> &'static str {
        match self {
            QuerySpace::Trajectories => "trajectories",
            QuerySpace::Features => "features",
        }
    }
}

/// Settings of the query generators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SynthesisConfig {
    /// The acquisition function every generator scores queries by.
    pub acquisition: Acquisition,
    /// Extra random restarts of active synthesis beyond the original's single start.
    pub restarts: usize,
    /// L-BFGS settings of the 38-variable synthesis.
    pub optimizer: optim::Settings,
    /// L-BFGS settings of the 10-variable planner.
    pub planner: optim::Settings,
    /// Plan the start of synthesis (and the non-active baseline's A and B) with the robust
    /// multi-start planner; false: from the drawn controls, as the original.
    pub robust_starts: bool,
    /// Size of the non-synthesis baseline's fixed candidate set.
    pub candidates: usize,
    /// The plausible library also counts as bad a drive the picture warns about: your car's
    /// body beyond a painted edge (`() over edge`) or the drive ending on course to touch the
    /// other car within a second (`! touch +…s`, `world::geometry::warned`), so no question
    /// sets two such drives against each other (`synthesis.plausible_warned_bad`, journal
    /// format 10 on); false: contact and the centre off the road only.
    pub plausible_warned_bad: bool,
}

impl Default for SynthesisConfig {
    fn default() -> Self {
        SynthesisConfig {
            acquisition: Acquisition::Volume,
            restarts: 0,
            // Measured (10 seeds, 200 queries, ideal teacher): capping the synthesis at 20
            // L-BFGS iterations gives m = 0.859, against 0.854 at 50 and 0.847 at 100; tighter
            // optimisation of the volume objective does not buy alignment. docs/results.md, "Fidelity to the paper".
            optimizer: optim::Settings {
                max_iters: 20,
                ..optim::Settings::default()
            },
            planner: optim::Settings {
                max_iters: 50,
                ..optim::Settings::default()
            },
            candidates: 50,
            robust_starts: false,
            // As `--preset paper` asks (and every release before journal format 10).
            plausible_warned_bad: false,
        }
    }
}

/// The generator for `method` in `space`. `seed` fixes once-per-run draws (the discrete
/// candidate set).
pub fn make_generator(
    method: Method,
    space: QuerySpace,
    cfg: &SynthesisConfig,
    world: &World,
    bounds: &Bounds,
    seed: u64,
) -> Box<dyn QueryGenerator> {
    use feature_space::{ActiveFeatures, DiscreteFeatures, RandomFeatures};
    match (space, method) {
        (QuerySpace::Trajectories, Method::Active) => Box::new(ActiveSynthesis::new(*cfg)),
        (QuerySpace::Trajectories, Method::NonActive) => Box::new(NonActive::new(*cfg)),
        (QuerySpace::Trajectories, Method::NonSynthesis) => {
            Box::new(NonSynthesis::new(cfg, world, bounds, seed))
        }
        (QuerySpace::Trajectories, Method::Plausible) => {
            Box::new(plausible::PlausibleDrives::new(*cfg, seed))
        }
        // In feature space every ψ is a plausible difference: the active choice.
        (QuerySpace::Features, Method::Plausible) => Box::new(ActiveFeatures::new(*cfg)),
        (QuerySpace::Features, Method::Active) => Box::new(ActiveFeatures::new(*cfg)),
        (QuerySpace::Features, Method::NonActive) => Box::new(RandomFeatures),
        (QuerySpace::Features, Method::NonSynthesis) => {
            Box::new(DiscreteFeatures::new(cfg, seed, world.feature_count()))
        }
    }
}

/// Every query variable drawn uniformly in its box (original `World.randomize()`).
pub fn random_vars(bounds: &Bounds, rng: &mut Stream) -> QueryVars<f64> {
    let (lo, hi) = QueryVars::bounds(bounds);
    QueryVars {
        values: std::array::from_fn(|i| rng.uniform_in(lo[i], hi[i])),
    }
}

/// Draws of [`random_vars`] tried before [`plausible_fallback`] in the road world.
pub const PLAUSIBLE_DRAWS: usize = 200;

/// Query variables uniform in the box and, in the road world, redrawn until the scenario (the
/// other car and the start gap) meets the world's limits; with `whole`, until A and B do too.
/// The paper's world: one draw, as the original.
pub fn random_query(
    world: &World,
    bounds: &Bounds,
    rng: &mut Stream,
    whole: bool,
) -> QueryVars<f64> {
    use crate::world::limits::{is_plausible, scenario_is_plausible};
    let first = random_vars(bounds, rng);
    if !world.has_limits() {
        return first;
    }
    let ok = |v: &QueryVars<f64>| {
        if whole {
            is_plausible(world, v)
        } else {
            scenario_is_plausible(world, v)
        }
    };
    let mut v = first;
    for _ in 0..PLAUSIBLE_DRAWS {
        if ok(&v) {
            return v;
        }
        v = random_vars(bounds, rng);
    }
    plausible_fallback(bounds, &v)
}

/// A plausible query near `v`: both cars pointed along the road with no steering, the other car
/// moved a start gap ahead if too close. Meets the road world's limits for any `v` in the box.
pub fn plausible_fallback(bounds: &Bounds, v: &QueryVars<f64>) -> QueryVars<f64> {
    use crate::world::query_vars::{
        CONTROLS_A, CONTROLS_B, HUMAN_START, OTHER_CONTROLS, OTHER_START,
    };
    let mut out = *v;
    let up = std::f64::consts::FRAC_PI_2;
    out.values[HUMAN_START + 2] = up;
    out.values[OTHER_START + 2] = up;
    for block in [OTHER_CONTROLS, CONTROLS_A, CONTROLS_B] {
        for t in 0..HORIZON {
            out.values[block + 2 * t] = 0.0;
        }
    }
    let (dx, dy) = (
        out.values[OTHER_START] - out.values[HUMAN_START],
        out.values[OTHER_START + 1] - out.values[HUMAN_START + 1],
    );
    if (dx * dx + dy * dy).sqrt() < crate::world::limits::START_GAP + 0.05 {
        let ahead = out.values[HUMAN_START + 1] + 0.3;
        out.values[OTHER_START + 1] = ahead.min(bounds.other_start_hi[1]);
    }
    out
}
