//! The planner: the human controls that maximise w·Φ in a given scenario. [`plan`] runs L-BFGS
//! from one start (the original's procedure, kept where the paper's method depends on it: the
//! start of active synthesis and the non-active baseline under `--preset paper`); [`plan_robust`]
//! runs it from many and keeps the best, and is used wherever a trajectory is planned *for* a
//! given w (relative reward, and the defaults' synthesis starts); [`plan_drive`] is what the car
//! drives for a w (the Likert phase): the robust plan, with contact a hard limit in the road
//! world.
//!
//! ```
//! use drivepref::plan::{plan_drive, touches};
//! use drivepref::world::World;
//! use drivepref::world::scenario_file::builtin_scenarios;
//! use drivepref::world::settings::ROAD_W_TRUE;
//! let world = World::road();
//! let scenario = &builtin_scenarios()[0].scenario;
//! let settings = drivepref::query::SynthesisConfig::default().planner;
//! let w = drivepref::reward::normalized(&ROAD_W_TRUE).unwrap();
//! let u = plan_drive(&world, &world.bounds(), scenario, &w, &settings);
//! assert!(!touches(&world, scenario, &u));
//! ```

use crate::optim::{self, maximize_in_box};
use crate::reward::Weights;
use crate::rng::{Purpose, Stream};
use crate::world::features::reward;
use crate::world::geometry::motion;
use crate::world::{Bounds, CONTROL_DIM, Control, HORIZON, Scenario, State, World, lift, value};
use nalgebra::{Const, U1};
use num_dual::DualSVec64;
use rayon::prelude::*;

const N: usize = HORIZON * CONTROL_DIM;
type D = DualSVec64<N>;

/// R = w·Φ of the human driving `controls` (flattened, 10 values) in `scenario`, and ∂R/∂controls,
/// exact by forward-mode dual numbers.
pub fn reward_and_gradient(
    world: &World,
    scenario: &Scenario,
    w: &Weights,
    controls: &[f64],
) -> (f64, Vec<f64>) {
    objective_and_gradient(world, scenario, w, controls, None)
}

/// Weight of the clear margin's penalties per unit ‖w‖, K·relu([`CLEAR_Q`] − q*)² +
/// K·relu(m + [`CLEAR_AIM`] − g)² (q* the collision feature's soft closest approach, g the footprint
/// gap in road units).
const CLEAR_PENALTY: f64 = 1e5;
/// The penalised polish first pushes the soft closest approach q* beyond this (q = 1: contact).
const CLEAR_Q: f64 = 1.1;
/// The penalised polish aims this far beyond the clear margin (road units), so that a polished
/// drive keeps it with the penalty's slack.
const CLEAR_AIM: f64 = 0.005;

/// [`reward_and_gradient`], less the clear margin's penalties when a margin m is asked for.
fn objective_and_gradient(
    world: &World,
    scenario: &Scenario,
    w: &Weights,
    controls: &[f64],
    margin: Option<(Clear, Limit)>,
) -> (f64, Vec<f64>) {
    let other = world
        .rollout(&scenario.other_start, &scenario.other_controls)
        .map(|s| s.map(lift::<D>));
    let start = scenario.human_start.map(lift::<D>);
    let u: [Control<D>; HORIZON] = std::array::from_fn(|t| {
        std::array::from_fn(|c| {
            let i = CONTROL_DIM * t + c;
            D::from_re(controls[i]).derivative(i)
        })
    });
    let human = world.rollout(&start, &u);
    let phi = world.features(&human, &other);
    let mut r = reward(w, &phi);
    if let Some((clear, limit)) = margin {
        use crate::world::clearance::{beyond_edges, min_gap};
        // Over the drive's steps, whatever `world.features_ahead` adds to φ₅: the seconds after
        // the end are `clear.ahead`'s, in the footprint gap below. (Read off φ₅ where it holds
        // the steps alone, as journals of format 8 on drive: the same value up to rounding.)
        let q = if world.features_ahead > 0.0 {
            crate::world::road_features::drive_closest_approach(&human, &other)
        } else {
            crate::world::road_features::soft_closest_approach(&phi)
        };
        // Out of the contact ellipse (where the gap is flat), then out to the margin; and inside
        // the painted edges as `limit` reads them.
        let edge = match limit {
            Limit::Body => beyond_edges(&world.road, &human, true),
            Limit::Centre => beyond_edges(&world.road, &human, false),
            Limit::Contact => lift::<D>(f64::NEG_INFINITY),
        } + CLEAR_AIM;
        // In the reward's own scale, so that c·w (c > 0) drives as w does.
        let k = CLEAR_PENALTY * crate::reward::norm(w);
        for short in [
            lift::<D>(CLEAR_Q) - q,
            lift::<D>(clear.margin + CLEAR_AIM) - min_gap(&human, &other, clear.ahead),
            edge,
        ] {
            if value(short) > 0.0 {
                r -= short * short * k;
            }
        }
    }
    (
        value(r),
        r.eps.unwrap_generic(Const::<N>, U1).as_slice().to_vec(),
    )
}

/// w·Φ in f64.
pub fn reward_of(
    world: &World,
    scenario: &Scenario,
    w: &Weights,
    u: &[Control<f64>; HORIZON],
) -> f64 {
    let other = world.rollout(&scenario.other_start, &scenario.other_controls);
    reward(
        w,
        &world.trajectory_features(&scenario.human_start, u, &other),
    )
}

fn flat(u: &[Control<f64>; HORIZON]) -> Vec<f64> {
    u.iter().flatten().copied().collect()
}

fn unflat(x: &[f64]) -> [Control<f64>; HORIZON] {
    std::array::from_fn(|t| [x[2 * t], x[2 * t + 1]])
}

fn control_box(bounds: &Bounds) -> (Vec<f64>, Vec<f64>) {
    (
        (0..N).map(|i| bounds.control_lo[i % CONTROL_DIM]).collect(),
        (0..N).map(|i| bounds.control_hi[i % CONTROL_DIM]).collect(),
    )
}

/// The controls maximising w·Φ in `scenario`, by bounded L-BFGS from `start`, and their reward.
fn plan_from(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    start: &[Control<f64>; HORIZON],
    settings: &optim::Settings,
) -> ([Control<f64>; HORIZON], f64) {
    let (lo, hi) = control_box(bounds);
    let f = |u: &[f64]| reward_and_gradient(world, scenario, w, u);
    let best = maximize_in_box(&f, &flat(start), &lo, &hi, settings);
    (unflat(&best.x), best.value)
}

/// The controls maximising w·Φ less the clearance's penalty, by bounded L-BFGS from `start`, and
/// that penalised objective's value.
fn plan_clear_from(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    start: &[Control<f64>; HORIZON],
    margin: (Clear, Limit),
    settings: &optim::Settings,
) -> Plan {
    let (lo, hi) = control_box(bounds);
    let f = |u: &[f64]| objective_and_gradient(world, scenario, w, u, Some(margin));
    let best = maximize_in_box(&f, &flat(start), &lo, &hi, settings);
    (unflat(&best.x), best.value)
}

/// The controls maximising w·Φ in `scenario`, by bounded L-BFGS from `start` (one start).
pub fn plan(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    start: &[Control<f64>; HORIZON],
    settings: &optim::Settings,
) -> [Control<f64>; HORIZON] {
    plan_from(world, bounds, scenario, w, start, settings).0
}

/// The best controls for w in `scenario` from a few manoeuvre starts (straight at three
/// accelerations, a gentle lane change either way), each run by L-BFGS to `settings`' limit:
/// about a tenth of [`plan_robust`]'s cost, for libraries of many drives (`query::plausible`).
pub fn plan_quick(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    settings: &optim::Settings,
) -> [Control<f64>; HORIZON] {
    let scale = |frac: f64, c: usize| scaled(bounds, frac, c);
    let starts = [(0usize, 0.0), (0, -0.9), (0, 0.9), (1, 0.0), (2, 0.0)].map(
        |(shape, a)| -> [Control<f64>; HORIZON] {
            std::array::from_fn(|t| [scale(STEER_SHAPES[shape][t], 0), scale(a, 1)])
        },
    );
    starts
        .iter()
        .map(|u| plan_from(world, bounds, scenario, w, u, settings))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or([[0.0, 0.0]; HORIZON], |p| p.0)
}

/// `frac` of control `c`'s bound on its side: of the upper bound if ≥ 0, else of the lower.
fn scaled(bounds: &Bounds, frac: f64, c: usize) -> f64 {
    if frac >= 0.0 {
        frac * bounds.control_hi[c]
    } else {
        -frac * bounds.control_lo[c]
    }
}

/// Steering shapes of the robust planner's manoeuvre starts, as fractions of the steering bound:
/// straight, a gentle and a sharp lane change either way, and a swerve-and-hold either way.
/// Fractions stay below 1: a start on a bound is a stationary point of the box's change of
/// variables ([`crate::optim`]), which L-BFGS could not leave.
const STEER_SHAPES: [[f64; HORIZON]; 7] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [0.45, 0.45, -0.45, -0.45, 0.0],
    [-0.45, -0.45, 0.45, 0.45, 0.0],
    [0.9, 0.9, -0.9, -0.9, 0.0],
    [-0.9, -0.9, 0.9, 0.9, 0.0],
    [0.9, 0.0, 0.0, -0.9, 0.0],
    [-0.9, 0.0, 0.0, 0.9, 0.0],
];
/// Acceleration levels of the manoeuvre starts, as fractions of the acceleration bounds.
const ACCEL_LEVELS: [f64; 3] = [-0.9, 0.0, 0.9];
/// Uniformly random starts added to the manoeuvres (a fixed stream: plans are deterministic).
pub const RANDOM_STARTS: usize = 48;
/// L-BFGS iterations of the screening run from every start.
pub const SCREEN_ITERS: u64 = 20;
/// Starts polished to full convergence after screening.
pub const POLISHED: usize = 8;
/// L-BFGS iterations of the clearance tier's screening run from every start: its line searches
/// cost more than the plain reward's (the penalty is stiff), and a few iterations rank the starts.
const CLEAR_SCREEN_ITERS: u64 = 5;
/// Starts polished to full convergence in the clearance's tier, after screening
/// ([`polish_clear`]).
const POLISHED_CLEAR: usize = 4;
/// Iteration cap of the polishing runs (at least; the planner setting if larger).
pub const POLISH_ITERS: u64 = 200;

/// The robust planner's starts: zero controls, `hint` (e.g. the last solution), the manoeuvre
/// grid `STEER_SHAPES` × `ACCEL_LEVELS`, and [`RANDOM_STARTS`] fixed random ones.
pub fn robust_starts(
    bounds: &Bounds,
    hint: Option<&[Control<f64>; HORIZON]>,
) -> Vec<[Control<f64>; HORIZON]> {
    let mut starts = vec![[[0.0, 0.0]; HORIZON]];
    starts.extend(hint.copied());
    let scale = |frac: f64, c: usize| scaled(bounds, frac, c);
    for shape in &STEER_SHAPES {
        for a in ACCEL_LEVELS {
            starts.push(std::array::from_fn(|t| [scale(shape[t], 0), scale(a, 1)]));
        }
    }
    let mut rng = Stream::new(0, Purpose::Planner, 0);
    for _ in 0..RANDOM_STARTS {
        starts.push(std::array::from_fn(|_| {
            std::array::from_fn(|c| rng.uniform_in(bounds.control_lo[c], bounds.control_hi[c]))
        }));
    }
    starts
}

/// Controls and their reward.
type Plan = ([Control<f64>; HORIZON], f64);

/// The robust planner's search: its starts, each screened (best first), and the best after
/// polishing.
struct Search {
    starts: Vec<[Control<f64>; HORIZON]>,
    screened: Vec<Plan>,
    best: Plan,
}

fn robust_search(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    hint: Option<&[Control<f64>; HORIZON]>,
    settings: &optim::Settings,
) -> Search {
    let screen = optim::Settings {
        max_iters: SCREEN_ITERS.min(settings.max_iters),
        ..*settings
    };
    let starts = robust_starts(bounds, hint);
    // In parallel, collected in the starts' order: the search does not depend on the threads.
    let mut screened: Vec<Plan> = starts
        .par_iter()
        .map(|s| plan_from(world, bounds, scenario, w, s, &screen))
        .collect();
    screened.sort_by(|a, b| b.1.total_cmp(&a.1));
    let best = polish_best(
        world,
        bounds,
        scenario,
        w,
        &screened,
        Some(screened[0]),
        settings,
        |_| true,
    )
    .unwrap_or(screened[0]);
    Search {
        starts,
        screened,
        best,
    }
}

/// Polish the first [`POLISHED`] of `candidates` (best first) to convergence and keep the best
/// of them and `best`; a polish that `keep` refuses counts as its unpolished candidate.
#[allow(clippy::too_many_arguments)]
fn polish_best(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    candidates: &[Plan],
    mut best: Option<Plan>,
    settings: &optim::Settings,
    keep: impl Fn(&[Control<f64>; HORIZON]) -> bool + Sync,
) -> Option<Plan> {
    let polish = optim::Settings {
        max_iters: settings.max_iters.max(POLISH_ITERS),
        ..*settings
    };
    // Polished in parallel, kept in the candidates' order (the same best on any threads).
    let kept: Vec<Plan> = candidates
        .par_iter()
        .take(POLISHED)
        .map(|(u, value)| {
            let polished = plan_from(world, bounds, scenario, w, u, &polish);
            if keep(&polished.0) {
                polished
            } else {
                (*u, *value)
            }
        })
        .collect();
    for plan in kept {
        if best.is_none_or(|b| plan.1 > b.1) {
            best = Some(plan);
        }
    }
    best
}

/// The best drive that keeps `keep` (which asks for the clearance `margin`). A drive that passes
/// the other car too near, or ends on course to touch it, is usually a small change from one that
/// keeps clear: a penalty pushes the best drives out, where filtering alone keeps only those that
/// were clear by chance. The starts are the first [`POLISHED`] of the whole pool and of its
/// `clear` part (those that keep it already, best first) and the manoeuvre grid (the drive that
/// keeps clear is often another manoeuvre than w's best); each is screened by
/// [`CLEAR_SCREEN_ITERS`] L-BFGS iterations on w·Φ less the clearance's penalty ([`plan_clear_from`]), the
/// [`POLISHED_CLEAR`] best of those are polished to convergence, and the best that keeps `keep`, by w·Φ, is driven
/// (the `clear` ones as they are count too).
#[allow(clippy::too_many_arguments)]
fn polish_clear(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    pool: &[Plan],
    clear: &[Plan],
    margin: (Clear, Limit),
    settings: &optim::Settings,
    keep: impl Fn(&[Control<f64>; HORIZON]) -> bool + Sync,
) -> Option<Plan> {
    let screen = optim::Settings {
        max_iters: CLEAR_SCREEN_ITERS.min(settings.max_iters),
        ..*settings
    };
    let polish = optim::Settings {
        max_iters: settings.max_iters.max(POLISH_ITERS),
        ..*settings
    };
    // Searched for w/‖w‖ (the iterations' tolerances are absolute), so that c·w (c > 0) drives
    // as w does; drives are compared by w's reward.
    let norm = crate::reward::norm(w);
    let unit: Weights = std::array::from_fn(|i| if norm > 0.0 { w[i] / norm } else { w[i] });
    let mut ranked = pool.to_vec();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
    let grid = robust_starts(bounds, None);
    let mut starts: Vec<&[Control<f64>; HORIZON]> = Vec::new();
    let manoeuvres = 1 + STEER_SHAPES.len() * ACCEL_LEVELS.len();
    for u in ranked
        .iter()
        .take(POLISHED)
        .chain(clear.iter().take(POLISHED))
        .map(|(u, _)| u)
        // Zero controls and the manoeuvres of `robust_starts`, without its random starts.
        .chain(grid.iter().take(manoeuvres))
    {
        // The pool holds the grid's starts too: each start once, so that the polished are
        // distinct drives.
        if !starts.contains(&u) {
            starts.push(u);
        }
    }
    // In parallel, kept in the starts' order (the same drive on any threads).
    let mut screened: Vec<Plan> = starts
        .par_iter()
        .map(|u| plan_clear_from(world, bounds, scenario, &unit, u, margin, &screen))
        .collect();
    screened.sort_by(|a, b| b.1.total_cmp(&a.1));
    let polished: Vec<[Control<f64>; HORIZON]> = screened
        .par_iter()
        .take(POLISHED_CLEAR)
        .map(|(u, _)| plan_clear_from(world, bounds, scenario, &unit, u, margin, &polish).0)
        .collect();
    let mut best: Option<Plan> = clear.first().copied();
    for u in polished.iter().chain(screened.iter().map(|(u, _)| u)) {
        if keep(u) {
            let plan = (*u, reward_of(world, scenario, w, u));
            if best.is_none_or(|b| plan.1 > b.1) {
                best = Some(plan);
            }
        }
    }
    best
}

/// The best controls for w in `scenario` over many starts ([`robust_starts`]): every start is
/// screened by [`SCREEN_ITERS`] L-BFGS iterations, the best [`POLISHED`] are run to `settings`'
/// limit, and the best result is kept. Deterministic.
pub fn plan_robust(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    hint: Option<&[Control<f64>; HORIZON]>,
    settings: &optim::Settings,
) -> [Control<f64>; HORIZON] {
    robust_search(world, bounds, scenario, w, hint, settings)
        .best
        .0
}

/// Whether the human car driving `u` touches the other car at some moment of the continuous
/// motion (the footprints of `world::geometry`, as a person sees it).
pub fn touches(world: &World, scenario: &Scenario, u: &[Control<f64>; HORIZON]) -> bool {
    let human = scenario.human_trajectory(world, u);
    let other = scenario.other_trajectory(world);
    crate::world::geometry::min_gap(&human.states, &other.states) <= 0.0
}

/// What the car drives for w: [`plan_robust`], with contact a hard limit in the `road` world, and
/// leaving the road one too where the world says so (`World::keep_on_road`, journal format 6 on);
/// first of all, where the world asks (`World::clear_ahead`, 1 s from journal format 8, and
/// `World::clear_margin`), keeping clear of the other car past the drive's end and by a margin,
/// found by [`polish_clear`].
/// A reward is a preference, not a safety case: a learned reward that weighs speed well above
/// collision may prefer to graze the other car (measured: 4 of 100 sporty-persona rewards did in
/// `overtake-slow-car`), and one that dislikes the outer lanes may prefer to leave the road
/// rather than steer back into one (measured: 1 of 30 cautious-persona rewards in
/// `drift-to-edge`). The road world already rules out what no car does (reversing); when the
/// reward's best trajectory breaks a limit, the car drives the best one the search found that
/// keeps them instead: of the screened runs and the starts themselves, the [`POLISHED`] best
/// that keep every limit are polished, and a polish that drifts out keeps its start. If none
/// keeps every limit, the best contact-free one is driven the same way (road kept or not); if
/// nothing is contact-free, the best trajectory is kept. The `paper` world, and a best
/// trajectory that keeps the limits, are exactly [`plan_robust`]'s.
pub fn plan_drive(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    settings: &optim::Settings,
) -> [Control<f64>; HORIZON] {
    plan_drive_and_own(world, bounds, scenario, w, settings).0
}

/// [`plan_drive`]'s drive, and the reward's own best from the same search (what
/// [`plan_robust`] returns), before a touching one is replaced.
pub fn plan_drive_and_own(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    settings: &optim::Settings,
) -> ([Control<f64>; HORIZON], [Control<f64>; HORIZON]) {
    let search = robust_search(world, bounds, scenario, w, None, settings);
    let best = search.best;
    if !world.has_limits() {
        return (best.0, best.0);
    }
    // Strictest first: each tier is tried where no drive found keeps the one before. The
    // strictest road limit with the clear margin (where the world asks for one) comes first.
    let road_tiers: &[Limit] = match (world.keep_on_road, world.keep_body_on_road) {
        (true, true) => &[Limit::Body, Limit::Centre, Limit::Contact],
        (true, false) => &[Limit::Centre, Limit::Contact],
        (false, _) => &[Limit::Contact],
    };
    let asked = Clear {
        margin: world.clear_margin,
        ahead: world.clear_ahead,
    };
    let tiers: Vec<(Limit, Clear)> = asked
        .is_asked()
        .then_some((road_tiers[0], asked))
        .into_iter()
        .chain(road_tiers.iter().map(|&l| (l, Clear::NONE)))
        .collect();
    // The other car drives the same whatever your car does: its motion sampled once.
    let other = motion(&scenario.other_trajectory(world).states);
    if keeps_limits(world, scenario, &other, &best.0, tiers[0].0, tiers[0].1) {
        return (best.0, best.0);
    }
    // The screened results, and the starts themselves (a start that brakes may keep clear where
    // every screened run was drawn into contact).
    let pool: Vec<Plan> = search
        .screened
        .iter()
        .copied()
        .chain(
            search
                .starts
                .iter()
                .map(|u| (*u, reward_of(world, scenario, w, u))),
        )
        .collect();
    // Every limit first; then the centre on the road (where no drive found keeps the whole body
    // on it); then contact alone (where none keeps to the road).
    for &(limit, clearance) in &tiers {
        let keeps = |u: &[Control<f64>; HORIZON]| {
            keeps_limits(world, scenario, &other, u, limit, clearance)
        };
        let mut clear: Vec<Plan> = pool.iter().copied().filter(|(u, _)| keeps(u)).collect();
        clear.sort_by(|a, b| b.1.total_cmp(&a.1));
        let found = if clearance.is_asked() {
            let margin = (clearance, limit);
            polish_clear(
                world, bounds, scenario, w, &pool, &clear, margin, settings, keeps,
            )
        } else {
            polish_best(world, bounds, scenario, w, &clear, None, settings, keeps)
        };
        if let Some(s) = found {
            return (s.0, best.0);
        }
    }
    (best.0, best.0)
}

/// What the car keeps from the other car beyond contact, where some drive does (`world.clear_margin`,
/// `world.clear_ahead`): a footprint gap over `margin` (road units), also for `ahead` seconds
/// past the drive's end with both cars going on as they end (the picture's `! touch +…s`).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Clear {
    margin: f64,
    ahead: f64,
}

impl Clear {
    /// Contact alone, over the drive.
    const NONE: Clear = Clear {
        margin: 0.0,
        ahead: 0.0,
    };

    fn is_asked(self) -> bool {
        self.margin > 0.0 || self.ahead > 0.0
    }
}

/// What a drive the car drives must keep, strictest first ([`plan_drive`]'s tiers).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Limit {
    /// Clear of the other car, and your car's whole body within the painted road edges
    /// (`World::keep_body_on_road`, journal format 7 on: the picture's `() over edge`).
    Body,
    /// Clear of the other car, and your car's centre on the road (`World::keep_on_road`).
    Centre,
    /// Clear of the other car.
    Contact,
}

/// Whether your car driving `u` keeps `limit`, the other car's motion being `other`
/// (`world::geometry::motion` of its states): over the continuous motion, contact as
/// [`touches`] reads it, the centre beyond a painted edge as `world::geometry::touches_or_leaves`
/// reads it, the footprint beyond one by `world::geometry::beyond_painted_edge` (the picture's
/// `() over edge`); and no nearer the other car than `clear` asks, going on past the end too.
fn keeps_limits(
    world: &World,
    scenario: &Scenario,
    other: &[State<f64>],
    u: &[Control<f64>; HORIZON],
    limit: Limit,
    clear: Clear,
) -> bool {
    use crate::world::geometry::{beyond_painted_edge, min_gap_along};
    let states = scenario.human_trajectory(world, u).states;
    let human = motion(&states);
    // A NaN gap is not contact, as `touches` reads it. Looking ahead, the clearance's gap covers
    // the drive's samples too (the same values).
    let gap = if clear.ahead > 0.0 {
        let other_states = scenario.other_trajectory(world).states;
        crate::world::clearance::min_gap(&states, &other_states, clear.ahead)
    } else {
        min_gap_along(&human, other)
    };
    let touching = gap <= clear.margin;
    let [lo, hi] = world.road.painted_edges();
    let off_road = |s: &State<f64>| match limit {
        Limit::Body => beyond_painted_edge(&world.road, s) > 0.0,
        Limit::Centre => s[0] < lo || s[0] > hi,
        Limit::Contact => false,
    };
    !touching && !human.iter().any(off_road)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn scenario() -> Scenario {
        Scenario {
            human_start: [0.02, 0.0, FRAC_PI_2 + 0.1, 0.5],
            other_start: [0.1, 0.2, FRAC_PI_2, 0.4],
            other_controls: [
                [0.3, -0.2],
                [0.1, 0.5],
                [-0.4, 0.0],
                [0.0, 1.0],
                [0.2, -1.0],
            ],
        }
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let world = World::default();
        let w = [-0.1, 0.16, -0.11, 0.87, -0.44, 0.0, 0.0, 0.0, 0.0, 0.0];
        let u: Vec<f64> = (0..N).map(|i| 0.3 * ((i as f64) * 1.7).sin()).collect();
        assert_exact_gradient(&world, &scenario(), &w, &u);
    }

    /// [`reward_and_gradient`] at `u` gives [`reward_of`] and its central finite differences.
    fn assert_exact_gradient(world: &World, s: &Scenario, w: &Weights, u: &[f64]) {
        let (r, g) = reward_and_gradient(world, s, w, u);
        assert!((r - reward_of(world, s, w, &unflat(u))).abs() < 1e-12);
        for i in 0..N {
            let h = 1e-6;
            let mut p = u.to_vec();
            p[i] += h;
            let mut m = u.to_vec();
            m[i] -= h;
            let fd = (reward_of(world, s, w, &unflat(&p)) - reward_of(world, s, w, &unflat(&m)))
                / (2.0 * h);
            assert!(
                (g[i] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "{i}: {} vs {fd}",
                g[i]
            );
        }
    }

    /// The road world's reward has the exact gradient, its collision and gap looking a second
    /// past the end too (`world.features_ahead`), where the cars end on course to touch: an
    /// oncoming car in your lane, your car braking.
    #[test]
    fn features_ahead_gradient_matches_finite_differences() {
        let world = World {
            features_ahead: 1.0,
            ..World::road()
        };
        let w = [-0.35, 0.35, 0.1, 0.3, -0.7, -0.4, -0.05, 0.1, -0.15, 0.25];
        let s = Scenario {
            human_start: [0.01, 0.0, FRAC_PI_2 + 0.05, 0.5],
            other_start: [0.0, 1.6, -FRAC_PI_2, 0.8],
            other_controls: [[0.0, 0.8]; HORIZON],
        };
        let u: Vec<f64> = (0..N)
            .map(|i| {
                if i % 2 == 1 {
                    -0.8
                } else {
                    0.1 * (i as f64).sin()
                }
            })
            .collect();
        let phi = |world: &World| {
            let other = s.other_trajectory(world);
            world.features(
                &s.human_trajectory(world, &unflat(&u)).states,
                &other.states,
            )
        };
        let (own, ahead) = (phi(&World::road()), phi(&world));
        assert!(
            own[4] < 0.1 && ahead[4] > 0.5,
            "clear for the drive, on course to touch after it: {} {}",
            own[4],
            ahead[4]
        );
        assert_exact_gradient(&world, &s, &w, &u);
    }

    /// The clear margin's penalised objective (road world, your car passing near the other car
    /// with its body over the edge) has the exact gradient too.
    #[test]
    fn clear_margin_gradient_matches_finite_differences() {
        let world = World::road();
        let w = crate::reward::normalized(&crate::world::settings::ROAD_W_TRUE).expect("unit");
        let s = Scenario {
            human_start: [0.17, 0.0, FRAC_PI_2 - 0.05, 0.5],
            other_start: [0.07, 0.2, FRAC_PI_2, 0.2],
            other_controls: [[0.0, 0.0]; HORIZON],
        };
        let u: Vec<f64> = (0..N).map(|i| 0.2 * ((i as f64) * 1.3).cos()).collect();
        for limit in [Limit::Body, Limit::Centre] {
            let clear = Clear {
                margin: 0.05,
                ahead: 1.0,
            };
            let margin = Some((clear, limit));
            let f = |u: &[f64]| objective_and_gradient(&world, &s, &w, u, margin);
            let (r, g) = f(&u);
            assert!(
                r < reward_and_gradient(&world, &s, &w, &u).0 - 1e-3,
                "penalised"
            );
            for i in 0..N {
                let h = 1e-7;
                let mut p = u.clone();
                p[i] += h;
                let mut m = u.clone();
                m[i] -= h;
                let fd = (f(&p).0 - f(&m).0) / (2.0 * h);
                assert!(
                    (g[i] - fd).abs() < 1e-4 * (1.0 + fd.abs()),
                    "{limit:?} {i}: {} vs {fd}",
                    g[i]
                );
            }
        }
    }

    #[test]
    fn planned_controls_beat_the_start_and_stay_in_bounds() {
        let world = World::default();
        let bounds = Bounds::default();
        let w = [-0.1, 0.16, -0.11, 0.87, -0.44, 0.0, 0.0, 0.0, 0.0, 0.0];
        let start = [[1.5, -0.5]; HORIZON];
        let u = plan(
            &world,
            &bounds,
            &scenario(),
            &w,
            &start,
            &optim::Settings::default(),
        );
        assert!(
            reward_of(&world, &scenario(), &w, &u) > reward_of(&world, &scenario(), &w, &start)
        );
        assert!(u.iter().all(|c| c[0].abs() <= 2.0 && c[1].abs() <= 1.0));
        // A reward for speed only accelerates to the top of the box.
        let fast = plan(
            &world,
            &bounds,
            &scenario(),
            &[0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            &start,
            &optim::Settings::default(),
        );
        assert!(fast.iter().all(|c| c[1] > 0.99), "{fast:?}");
    }

    #[test]
    fn the_car_never_drives_into_the_other_car_when_it_can_keep_clear() {
        let world = World::road();
        let bounds = world.bounds();
        let settings = crate::query::SynthesisConfig::default().planner;
        let scenarios = crate::world::scenario_file::builtin_scenarios();
        // Rewards from one that loves contact to sporty ones that weigh speed over collision.
        let rewards: [Weights; 4] = [
            [0.0, 0.0, 0.3, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-0.1, 0.1, 0.7, 0.1, -0.3, -0.1, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.8, 0.0, -0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-0.35, 0.35, 0.1, 0.3, -0.7, -0.4, 0.0, 0.0, 0.0, 0.0],
        ];
        let mut avoided = 0;
        for w in &rewards {
            for sc in &scenarios {
                let s = &sc.scenario;
                let robust = plan_robust(&world, &bounds, s, w, None, &settings);
                let drive = plan_drive(&world, &bounds, s, w, &settings);
                let other = motion(&s.other_trajectory(&world).states);
                let asked = Clear {
                    margin: world.clear_margin,
                    ahead: world.clear_ahead,
                };
                if keeps_limits(&world, s, &other, &robust, Limit::Body, asked) {
                    // A best trajectory that keeps clear (by the margin) and on the road is
                    // driven as it is.
                    assert_eq!(drive, robust, "{}", sc.name);
                    continue;
                }
                if !touches(&world, s, &robust) {
                    // It leaves the road (or its body crosses the edge): the drive keeps clear,
                    // and no better than the best.
                    assert!(!touches(&world, s, &drive), "{} {w:?}", sc.name);
                    assert!(
                        reward_of(&world, s, w, &drive) <= reward_of(&world, s, w, &robust) + 1e-9
                    );
                    continue;
                }
                // Zero controls keep clear in every built-in scenario (scenario_file's test),
                // so a contact-free trajectory exists: the car drives one.
                assert!(!touches(&world, s, &drive), "{} {w:?}", sc.name);
                assert!(reward_of(&world, s, w, &drive) <= reward_of(&world, s, w, &robust) + 1e-9);
                avoided += 1;
            }
        }
        assert!(avoided >= 5, "the test meets contact: {avoided}");
        // The paper's world is planned exactly as before.
        let paper = World::paper();
        let s = &scenarios[0].scenario;
        let w = rewards[0];
        assert_eq!(
            plan_drive(&paper, &paper.bounds(), s, &w, &settings),
            plan_robust(&paper, &paper.bounds(), s, &w, None, &settings)
        );
    }

    /// A person's learned reward ("the left lane, half speed, clear", ten answers) overtakes the
    /// slow car within 0.03 of its corner; asked for that margin (`world.clear_margin`), the car
    /// passes it wider at a small cost in reward, rather than falling back behind it.
    #[test]
    fn a_clear_margin_keeps_the_car_out_of_a_near_miss() {
        let world = World::road();
        let bounds = world.bounds();
        let settings = crate::query::SynthesisConfig::default().planner;
        let s = &builtin("overtake-slow-car");
        let w = crate::reward::normalized(&[
            -0.1, 0.1, -0.08, 0.1, -0.31, -0.26, 0.42, -0.32, -0.1, 0.19,
        ])
        .expect("unit");
        let gap = |u: &[Control<f64>; HORIZON]| {
            crate::world::geometry::min_gap(
                &s.human_trajectory(&world, u).states,
                &s.other_trajectory(&world).states,
            )
        };
        let near = plan_drive(&world, &bounds, s, &w, &settings);
        assert!(gap(&near) > 0.0 && gap(&near) < CLEAR, "{}", gap(&near));
        const CLEAR: f64 = crate::world::limits::CLEAR_MARGIN;
        let careful = World {
            clear_margin: CLEAR,
            ..world.clone()
        };
        let wide = plan_drive(&careful, &bounds, s, &w, &settings);
        assert!(gap(&wide) > CLEAR, "{}", gap(&wide));
        assert!(keeps(&world, s, &wide, Limit::Body));
        let (r_near, r_wide) = (
            reward_of(&world, s, &w, &near),
            reward_of(&world, s, &w, &wide),
        );
        assert!(r_wide < r_near, "{r_wide} {r_near}");
        // Falling back behind the slow car (what filtering the search's drives alone found)
        // costs 0.19; the penalised polish passes wider for a sixth of that.
        assert!(r_near - r_wide < 0.1, "{r_wide} {r_near}");
        // Your car ends beside the slow car or beyond it, not behind.
        let end = s.human_trajectory(&world, &wide).states[HORIZON];
        let other_end = s.other_trajectory(&world).states[HORIZON];
        assert!(end[0] < other_end[0] - 0.05, "{end:?} {other_end:?}");
    }

    /// A person's learned reward ("the right lane, moderate, well clear", ten answers, seed 34)
    /// brakes in the lane of an oncoming car that coasts (`head-on-swerve` as it was until
    /// 2026-12-24, the other car's controls zero, so friction slows it to 0.22): clear for the
    /// drive's second, but the cars meet 0.3 s after it (the picture's `! touch +0.3s`). Asked
    /// to keep clear for a second more (`world.clear_ahead`, journal format 8's default), the car
    /// moves over to the right lane at about the same reward.
    #[test]
    fn keeping_clear_ahead_moves_out_of_an_oncoming_car() {
        let careful = World::road();
        assert_eq!(careful.clear_ahead, 1.0);
        let world = World {
            clear_ahead: 0.0,
            ..careful.clone()
        };
        let bounds = world.bounds();
        let settings = crate::query::SynthesisConfig::default().planner;
        let s = &Scenario {
            other_controls: [[0.0, 0.0]; HORIZON],
            ..builtin("head-on-swerve")
        };
        let w = crate::reward::normalized(&[
            -0.269, 0.250, 0.026, 0.115, -0.393, -0.455, 0.165, 0.220, -0.091, 0.229,
        ])
        .expect("unit");
        let other = s.other_trajectory(&world).states;
        let gap_ahead = |u: &[Control<f64>; HORIZON]| {
            crate::world::clearance::min_gap(&s.human_trajectory(&world, u).states, &other, 1.0)
        };
        let braking = plan_drive(&world, &bounds, s, &w, &settings);
        assert!(!touches(&world, s, &braking));
        assert_eq!(
            gap_ahead(&braking),
            0.0,
            "it meets the oncoming car after the end"
        );
        let swerving = plan_drive(&careful, &bounds, s, &w, &settings);
        assert!(gap_ahead(&swerving) > 0.0);
        assert!(keeps(&world, s, &swerving, Limit::Body));
        let end = s.human_trajectory(&world, &swerving).states[HORIZON];
        assert!(end[0] > 0.08, "in the right lane: {end:?}");
        let (r_brake, r_swerve) = (
            reward_of(&world, s, &w, &braking),
            reward_of(&world, s, &w, &swerving),
        );
        assert!(
            r_swerve <= r_brake && r_brake - r_swerve < 0.02,
            "{r_swerve} {r_brake}"
        );
    }

    /// In `head-on-swerve` the oncoming car holds its speed down your lane (its accelerator
    /// against friction), as the scenario says: a reward that kept to its lane (a person's,
    /// "the middle lane, moderate, never close", ten answers, seed 35, which braked to a stop
    /// there when the car coasted) now swerves into the next lane and passes it clear.
    #[test]
    fn the_head_on_car_holds_its_speed_and_the_car_swerves() {
        let world = World::road();
        let bounds = world.bounds();
        let settings = crate::query::SynthesisConfig::default().planner;
        let s = &builtin("head-on-swerve");
        let other = s.other_trajectory(&world).states;
        assert!(other.iter().all(|x| (x[3] - 0.6).abs() < 1e-3), "{other:?}");
        let w = crate::reward::normalized(&[
            -0.260, 0.305, -0.014, 0.131, -0.256, -0.162, -0.336, -0.461, -0.045, 0.302,
        ])
        .expect("unit");
        let drive = plan_drive(&world, &bounds, s, &w, &settings);
        let human = s.human_trajectory(&world, &drive).states;
        assert!(!touches(&world, s, &drive));
        assert!(crate::world::clearance::min_gap(&human, &other, 1.0) > 0.0);
        assert!(
            human[HORIZON][0].abs() > 0.08,
            "in another lane: {:?}",
            human[HORIZON]
        );
        assert!(human[HORIZON][3] > 0.3, "not stopped: {:?}", human[HORIZON]);
    }

    /// The clearance's search drives c·w (c > 0) as it drives w, whatever the scale of the
    /// iterations' absolute tolerances: from the same pool, three rewards drawn from the normal
    /// and four times them choose the same drive in every built-in scenario where the best drive
    /// ends on course to touch. Four, a power of two, scales w/‖w‖ without rounding, so the test
    /// sees the scale alone (without the normalisation it fails: the iterations' absolute
    /// tolerances stop at other drives). Rounding alone is not so harmless: with three times
    /// them, the drives of one reward of the three differ by up to 0.026 road units and 7 % of
    /// reward (`overtake-slow-car`), a search that ends on the clearance's edge (measured
    /// 2026-12-24; left as it is).
    #[test]
    fn the_clearance_search_drives_a_scaled_reward_as_the_reward() {
        let world = World::road();
        let bounds = world.bounds();
        let settings = crate::query::SynthesisConfig::default().planner;
        let mut rng = crate::rng::Stream::new(5, crate::rng::Purpose::Planner, 1);
        let asked = Clear {
            margin: 0.0,
            ahead: world.clear_ahead,
        };
        let mut met = 0;
        for _ in 0..3 {
            let w: Weights = std::array::from_fn(|_| rng.normal());
            let big: Weights = w.map(|x| 4.0 * x);
            for sc in crate::world::scenario_file::builtin_scenarios() {
                let s = &sc.scenario;
                let other = motion(&s.other_trajectory(&world).states);
                let keeps = |u: &[Control<f64>; HORIZON]| {
                    keeps_limits(&world, s, &other, u, Limit::Body, asked)
                };
                let search = robust_search(&world, &bounds, s, &w, None, &settings);
                if keeps(&search.best.0) {
                    continue;
                }
                met += 1;
                let pool: Vec<Plan> = search.screened.clone();
                let clear: Vec<Plan> = pool.iter().copied().filter(|p| keeps(&p.0)).collect();
                let drive = |w: &Weights| {
                    let rescored: Vec<Plan> = pool
                        .iter()
                        .map(|p| (p.0, reward_of(&world, s, w, &p.0)))
                        .collect();
                    let clear: Vec<Plan> = clear
                        .iter()
                        .map(|p| (p.0, reward_of(&world, s, w, &p.0)))
                        .collect();
                    let m = (asked, Limit::Body);
                    polish_clear(
                        &world, &bounds, s, w, &rescored, &clear, m, &settings, keeps,
                    )
                    .map(|p| p.0)
                };
                let (a, b) = (drive(&w), drive(&big));
                assert_eq!(a.is_some(), b.is_some(), "{}", sc.name);
                if let (Some(a), Some(b)) = (a, b) {
                    let (ta, tb) = (
                        s.human_trajectory(&world, &a),
                        s.human_trajectory(&world, &b),
                    );
                    let apart = ta
                        .states
                        .iter()
                        .zip(&tb.states)
                        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
                        .fold(0.0, f64::max);
                    assert!(apart < 1e-6, "{}: {apart} {w:?}", sc.name);
                }
            }
        }
        assert!(met >= 3, "the test meets the clearance's tier: {met}");
    }

    /// The built-in `drift-to-edge` scenario: you start angled towards the right road edge.
    fn drift_to_edge() -> Scenario {
        builtin("drift-to-edge")
    }

    /// A built-in scenario by name.
    fn builtin(name: &str) -> Scenario {
        crate::world::scenario_file::builtin_scenarios()
            .into_iter()
            .find(|s| s.name == name)
            .expect(name)
            .scenario
    }

    /// [`keeps_limits`] with the other car's motion sampled here.
    fn keeps(world: &World, s: &Scenario, u: &[Control<f64>; HORIZON], limit: Limit) -> bool {
        keeps_limits(
            world,
            s,
            &motion(&s.other_trajectory(world).states),
            u,
            limit,
            Clear::NONE,
        )
    }

    /// A learned reward (the active method's for the cautious persona, seed 3, 20 answers) that
    /// dislikes the outer lanes leaves the road in `drift-to-edge` rather than steer back into
    /// the right lane: the car keeps to the road where the world says so (format 6), and drives
    /// the reward's own plan where only contact is a limit (format 5).
    #[test]
    fn the_car_keeps_to_the_road_when_the_world_says_so() {
        let world = World::road();
        let bounds = world.bounds();
        let settings = crate::query::SynthesisConfig::default().planner;
        let s = &drift_to_edge();
        let w: Weights = [
            -0.266, 0.113, -0.285, 0.196, -0.339, -0.444, -0.261, -0.347, -0.092, 0.178,
        ];
        let own = plan_robust(&world, &bounds, s, &w, None, &settings);
        assert!(
            !keeps(&world, s, &own, Limit::Centre),
            "its own plan leaves the road"
        );
        assert!(!touches(&world, s, &own));
        let drive = plan_drive(&world, &bounds, s, &w, &settings);
        assert!(keeps(&world, s, &drive, Limit::Centre), "{drive:?}");
        assert!(reward_of(&world, s, &w, &drive) < reward_of(&world, s, &w, &own));
        let contact_only = World {
            keep_on_road: false,
            ..world.clone()
        };
        assert_eq!(plan_drive(&contact_only, &bounds, s, &w, &settings), own);
    }

    /// A person's learned reward (ten answers for "the middle lane, moderate, well clear", seed
    /// 61) drives along `drift-to-edge`'s right edge with the body over it when only the centre
    /// must stay on the road (format 6); from format 7 it steers back where a drive found does.
    #[test]
    fn the_car_keeps_its_body_on_the_road() {
        let world = World::road();
        let bounds = world.bounds();
        let settings = crate::query::SynthesisConfig::default().planner;
        let s = &drift_to_edge();
        let w: Weights = [
            -0.278, 0.214, -0.172, 0.187, -0.429, -0.368, -0.140, -0.348, -0.126, 0.127,
        ];
        let centre_only = World {
            keep_body_on_road: false,
            ..world.clone()
        };
        let by_centre = plan_drive(&centre_only, &bounds, s, &w, &settings);
        assert!(keeps(&world, s, &by_centre, Limit::Centre));
        assert!(
            !keeps(&world, s, &by_centre, Limit::Body),
            "the centre-only drive crosses the edge"
        );
        let drive = plan_drive(&world, &bounds, s, &w, &settings);
        assert!(keeps(&world, s, &drive, Limit::Body), "{drive:?}");
        assert!(reward_of(&world, s, &w, &drive) < reward_of(&world, s, &w, &by_centre));
    }
}
