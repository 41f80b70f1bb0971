//! The road world's limits on a query: what a box cannot say. The other car stays on the road
//! (its footprint inside the painted edges at every state), the two cars start at least a car
//! length apart, and the human car's two trajectories stay inside the drawn pane. (Speed ≥ 0 is
//! kept by the road world's dynamics itself.) The paper's world has none of these. The limits
//! bind the generators that check them (active synthesis, plausible, non-synthesis); the
//! non-active baseline's A and B are planned, not checked, and can leave the pane
//! (|x| up to 0.62 seen).
//!
//! Synthesis keeps them by a smooth penalty K·Σ relu(g + margin)² subtracted from the acquisition
//! (exact gradients through the same dual numbers), and a query is used only if it meets them
//! exactly ([`is_plausible`]).

use super::road_features::{CAR_LENGTH, CAR_WIDTH};
use super::{HORIZON, QueryVars, Scalar, State, World, WorldModel, lift, value};

/// Half the width of the drawn pane (the lane plot shows x ∈ [−0.30, 0.30]).
pub const PANE_HALF_WIDTH: f64 = 0.30;
/// The human car's centre stays within this of the road's centre line (inside the pane with a
/// margin).
pub const HUMAN_LIMIT: f64 = PANE_HALF_WIDTH - 0.03;
/// The other car's centre stays within this: its footprint inside the painted edges (±0.195).
pub const OTHER_LIMIT: f64 = 0.195 - CAR_WIDTH / 2.0;
/// Smallest distance between the two cars' starting centres: the diagonal of a footprint
/// (√(L² + W²) = 0.1677, rounded up; more than a car length), so that two footprints cannot overlap at the
/// start whatever their headings.
pub const START_GAP: f64 = 0.168;

/// A gap between the footprints (road units, a fifth of a car length) the drive planned for a
/// reward can be asked to keep from the other car (`world.clear_margin = 0.03`; off by default):
/// a drive that passes nearer is a near miss (the picture's `x near miss`, the same distance).
pub const CLEAR_MARGIN: f64 = 0.03;

/// How long past a planned drive's end (seconds) it keeps clear of the other car, both going on
/// as they end, where some drive does (`world.clear_ahead`'s default, journal format 8 on): a
/// drive that is clear for its second but ends on course to touch (the picture's `! touch +…s`)
/// was rated 1–2 of 7 by each of three people at the terminal (docs/results.md).
pub const CLEAR_AHEAD: f64 = 1.0;

const _: () = assert!(START_GAP * START_GAP >= CAR_LENGTH * CAR_LENGTH + CAR_WIDTH * CAR_WIDTH);
/// Penalty weight K.
pub const PENALTY: f64 = 1e5;
/// The penalty aims this far inside each limit, so that optimised queries meet them exactly.
pub const MARGIN: f64 = 0.005;

fn relu_sq<T: Scalar>(g: T) -> T {
    if value(g) > 0.0 {
        g * g
    } else {
        lift::<T>(0.0)
    }
}

/// K·Σ relu(g + margin)² over the limits, for the rolled-out cars.
pub fn penalty<T: Scalar>(
    other: &[State<T>; HORIZON + 1],
    a: &[State<T>; HORIZON + 1],
    b: &[State<T>; HORIZON + 1],
) -> T {
    let mut sum = lift::<T>(0.0);
    for s in other {
        sum += relu_sq(s[0] - lift::<T>(OTHER_LIMIT - MARGIN));
        sum += relu_sq(-s[0] - lift::<T>(OTHER_LIMIT - MARGIN));
    }
    for s in a[1..].iter().chain(&b[1..]) {
        sum += relu_sq(s[0] - lift::<T>(HUMAN_LIMIT - MARGIN));
        sum += relu_sq(-s[0] - lift::<T>(HUMAN_LIMIT - MARGIN));
    }
    let (dx, dy) = (other[0][0] - a[0][0], other[0][1] - a[0][1]);
    let gap = (dx * dx + dy * dy + lift::<T>(1e-12)).sqrt();
    sum += relu_sq(lift::<T>(START_GAP + MARGIN) - gap);
    sum * PENALTY
}

/// True when the other car's part of the query (its start and controls, and the start gap) is
/// plausible in `world`.
pub fn scenario_is_plausible(world: &World, vars: &QueryVars<f64>) -> bool {
    if world.model == WorldModel::Paper {
        return true;
    }
    let other = world.rollout(&vars.other_start(), &vars.other_controls());
    let h = vars.human_start();
    let gap = ((other[0][0] - h[0]).powi(2) + (other[0][1] - h[1]).powi(2)).sqrt();
    other
        .iter()
        .all(|s| s[0].abs() <= OTHER_LIMIT && s[3] >= 0.0)
        && gap >= START_GAP
}

/// True when the human car's trajectory from the query's start under `controls` stays in the pane.
pub fn human_is_plausible(
    world: &World,
    vars: &QueryVars<f64>,
    controls: &[super::Control<f64>; HORIZON],
) -> bool {
    human_states_plausible(world, &world.rollout(&vars.human_start(), controls))
}

/// True when your car's states stay in the drawn pane ([`HUMAN_LIMIT`]) moving forward (always,
/// in the paper's world).
pub fn human_states_plausible(world: &World, states: &[State<f64>]) -> bool {
    world.model == WorldModel::Paper
        || states
            .iter()
            .all(|s| s[0].abs() <= HUMAN_LIMIT && s[3] >= 0.0)
}

/// True when the whole query meets the world's limits (always, in the paper's world).
pub fn is_plausible(world: &World, vars: &QueryVars<f64>) -> bool {
    scenario_is_plausible(world, vars)
        && human_is_plausible(world, vars, &vars.controls_a())
        && human_is_plausible(world, vars, &vars.controls_b())
}

/// Two of your car's trajectories closer than this everywhere (road units) look the same.
pub const SAME_DRIVE: f64 = 0.03;

/// True when some answer to the query can help (always, in the paper's world): not both options
/// touching the other car within the first step (0.2 s; then the scenario decides, not your
/// drive), and A and B [`SAME_DRIVE`] apart at some step. The `plausible` method asks such queries only.
pub fn is_answerable(world: &World, vars: &QueryVars<f64>) -> bool {
    if world.model == WorldModel::Paper {
        return true;
    }
    let other = world.rollout(&vars.other_start(), &vars.other_controls());
    let a = world.rollout(&vars.human_start(), &vars.controls_a());
    let b = world.rollout(&vars.human_start(), &vars.controls_b());
    answerable_states(&other, &a, &b)
}

/// [`is_answerable`] of the rolled-out cars (the road world's rule).
pub fn answerable_states(
    other: &[State<f64>; HORIZON + 1],
    a: &[State<f64>; HORIZON + 1],
    b: &[State<f64>; HORIZON + 1],
) -> bool {
    use super::geometry::{footprints_overlap, motion};
    let other_first = motion(&other[..2]);
    let touches_at_once = |h: &[State<f64>; HORIZON + 1]| {
        motion(&h[..2])
            .iter()
            .zip(&other_first)
            .any(|(x, y)| footprints_overlap(x, y))
    };
    if touches_at_once(a) && touches_at_once(b) {
        return false;
    }
    a.iter()
        .zip(b)
        .any(|(x, y)| ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt() >= SAME_DRIVE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2 as UP;

    #[test]
    fn questions_no_answer_can_help_are_told_apart() {
        let world = World::road();
        let human = [0.0, 0.0, UP, 0.5];
        let keep = [[0.0, 0.5]; HORIZON];
        let left = [[1.0, 0.5]; HORIZON];
        // The other car right behind yours, much faster: it hits you within 0.2 s whatever you do.
        let rear = [0.0, -0.16, UP, 1.0];
        let fast = [[0.0, 1.0]; HORIZON];
        let q = QueryVars::from_parts(&human, &rear, &fast, &keep, &left);
        assert!(!is_answerable(&world, &q));
        // The same two drives with the other car far ahead: answerable.
        let ahead = [-0.13, 0.6, UP, 0.5];
        let q = QueryVars::from_parts(&human, &ahead, &keep, &keep, &left);
        assert!(is_answerable(&world, &q));
        // A and B the same drive: not.
        let q = QueryVars::from_parts(&human, &ahead, &keep, &keep, &keep);
        assert!(!is_answerable(&world, &q));
        // The paper's world: always (its synthesis is the paper's).
        assert!(is_answerable(&World::paper(), &q));
    }
}
