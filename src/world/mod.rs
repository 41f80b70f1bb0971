//! The driving worlds, generic over the scalar: the paper's 2D world (Sadigh et al., RSS 2017,
//! Sec. VI) and the `road` world (features that mean what a person sees).
//!
//! Everything here is written once for any [`Scalar`]: plain `f64` for simulation and drawing,
//! and `num_dual` dual numbers when an optimiser needs exact derivatives. This module knows nothing
//! of posteriors, queries or terminals.
//!
//! **The seam.** A world is its dynamics, its features and its limits; [`World`] dispatches on
//! [`WorldModel`] to the paper's ([`features`], [`Dynamics::step`]) or the road's
//! ([`road_features`], [`Dynamics::step_forward`], [`limits`]). The posterior, synthesis, journal
//! and faces are shared. Feature vectors have a fixed capacity of [`FEATURE_DIM`] = 10 entries; a
//! world with fewer features (the paper's 5, `road-6`'s 6) leaves the rest at exactly 0, so every dot product,
//! norm and random draw is that of its own dimension ([`World::feature_count`]).
//!
//! ```
//! use drivepref::world::{HORIZON, World};
//! let world = World::road();
//! assert_eq!(world.feature_count(), 10);
//! // Rolled out from rest and braking hard, a car of the road world never reverses.
//! let x0 = [0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0];
//! let states = world.rollout(&x0, &[[0.0, -1.0]; HORIZON]);
//! assert!(states.iter().all(|s| s[3] >= 0.0 && s[1] >= 0.0));
//! ```

pub mod bounds;
pub mod car;
pub mod clearance;
pub mod features;
pub mod geometry;
pub mod limits;
pub mod model;
pub mod query_vars;
pub mod road;
pub mod road_features;
pub mod scenario;
pub mod scenario_file;
pub mod settings;
pub mod trajectory;

pub use bounds::Bounds;
pub use car::{CONTROL_DIM, Control, Dynamics, HORIZON, STATE_DIM, State};
pub use features::{FEATURE_DIM, Features};
pub use model::WorldModel;
pub use query_vars::{QUERY_DIM, QueryVars};
pub use road::Road;
pub use scenario::Scenario;
pub use trajectory::Trajectory;

use num_dual::DualNum;

/// A number the world can be evaluated with: `f64`, or a dual number over `f64`.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// Lift a constant into the scalar type.
#[inline]
pub fn lift<T: Scalar>(x: f64) -> T {
    T::from(x)
}

/// The world: its model, car dynamics and road. Both cars obey the same dynamics.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub model: WorldModel,
    pub dynamics: Dynamics,
    pub road: Road,
    /// How the road world's roughness counts a change (`world.roughness`; no effect elsewhere).
    pub roughness: road_features::Roughness,
    /// Whether the drive planned for a reward in the road world keeps your car's centre on the
    /// road as a hard limit, as it keeps it off the other car (`world.keep_on_road`, journal
    /// format 6 on; [`crate::plan::plan_drive`]). No effect in the paper's world.
    pub keep_on_road: bool,
    /// Whether the drive planned for a reward in the road world keeps your car's whole body
    /// within the painted road edges where some drive found does, before its centre alone
    /// (`world.keep_body_on_road`, journal format 7 on; needs `keep_on_road`).
    pub keep_body_on_road: bool,
    /// The gap (road units) the drive planned for a reward in the road world keeps from the other
    /// car where some drive found does, before mere contact (`world.clear_margin`; 0, the
    /// default: contact alone). [`limits::CLEAR_MARGIN`], the picture's "near miss", is the
    /// measured suggestion (docs/results.md, "Keeping clear").
    pub clear_margin: f64,
    /// Seconds past the drive's end over which that drive also keeps clear (and `clear_margin`
    /// away) where some drive does, with both cars going on as they end, heading and speed held
    /// (`world.clear_ahead`, journal format 8 on: [`limits::CLEAR_AHEAD`]; 0 before, the drive's
    /// own second). The picture's `! touch +…s` looks as far.
    pub clear_ahead: f64,
    /// Seconds past the drive's end that the road world's collision and gap features also look
    /// over, both cars going on as they end (`world.features_ahead`; 0, the default: the drive's
    /// own second). With it a reward can say "not ending on course to touch", which the drive's
    /// second alone cannot.
    pub features_ahead: f64,
    /// Whether the road world's prior also knows [`road_features::SHAPE_SIGNS`]
    /// (`world.shape_signs`, journal format 7 on). No effect in `paper` and `road-6`.
    pub shape_signs: bool,
    /// The signs the prior knows, one per feature, given in full (`world.prior_signs`; None, the
    /// default: the world's own, [`World::prior_signs`]). For measuring what a prior's knowledge
    /// buys (docs/results.md, "Could any prior make it 0?").
    pub explicit_signs: Option<[i8; FEATURE_DIM]>,
}

impl Default for World {
    /// The paper's world with the original constants, and today's road settings (which it does
    /// not use), as `[world]`'s defaults give them.
    fn default() -> Self {
        World {
            model: WorldModel::default(),
            dynamics: Dynamics::default(),
            road: Road::default(),
            roughness: road_features::Roughness::default(),
            keep_on_road: true,
            keep_body_on_road: true,
            clear_margin: 0.0,
            clear_ahead: limits::CLEAR_AHEAD,
            features_ahead: 0.0,
            shape_signs: true,
            explicit_signs: None,
        }
    }
}

impl World {
    /// The paper's world with the original constants.
    pub fn paper() -> Self {
        World::default()
    }

    /// The road world with the original road and dynamics constants.
    pub fn road() -> Self {
        World {
            model: WorldModel::Road,
            ..World::default()
        }
    }

    /// Number of features (and weights) of this world: 5 (paper), 10 (road) or 6 (road-6).
    pub fn feature_count(&self) -> usize {
        self.model.feature_count()
    }

    /// The features' names, in order.
    pub fn feature_names(&self) -> &'static [&'static str] {
        self.model.feature_names()
    }

    /// The features' short names (file keys).
    pub fn feature_keys(&self) -> &'static [&'static str] {
        self.model.feature_keys()
    }

    /// The sign each weight must have under the posterior's prior (+1: ≥ 0, −1: ≤ 0, 0: either):
    /// the model's [`WorldModel::weight_signs`], and in the road world with `shape_signs` also
    /// [`road_features::SHAPE_SIGNS`]; or, where `world.prior_signs` gives them, those
    /// ([`World::explicit_signs`]). The plausible method's library draws its rewards here too.
    pub fn prior_signs(&self) -> [i8; FEATURE_DIM] {
        if let Some(signs) = self.explicit_signs {
            return signs;
        }
        let mut signs = self.model.weight_signs();
        if self.shape_signs && self.model == WorldModel::Road {
            let shape = pad_signs(&road_features::SHAPE_SIGNS);
            for (s, &x) in signs.iter_mut().zip(&shape) {
                if x != 0 {
                    *s = x;
                }
            }
        }
        signs
    }

    /// Whether the world has limits beyond the box of its variables (the road world's
    /// [`limits`]: cars never reverse, contact is a hard limit of a planned drive, a query's
    /// scenario and drives must be plausible). The paper's world has none: its queries are
    /// drawn and planned as the original code does.
    pub fn has_limits(&self) -> bool {
        self.model.is_road()
    }

    /// The smoothing ε of the dynamics' stop (`v ← (v + √(v² + ε²))/2`), in a world whose cars
    /// never reverse; None where they may.
    pub fn stop_smoothing(&self) -> Option<f64> {
        self.model.is_road().then_some(car::STOP_SMOOTHING)
    }

    /// The box of every query variable in this world.
    pub fn bounds(&self) -> Bounds {
        if self.model.is_road() {
            Bounds::road()
        } else {
            Bounds::default()
        }
    }

    /// One step of the dynamics (eq. 17; in the road world, speed kept ≥ 0).
    #[inline]
    pub fn step<T: Scalar>(&self, x: &State<T>, u: &Control<T>) -> State<T> {
        if self.model.is_road() {
            self.dynamics.step_forward(x, u)
        } else {
            self.dynamics.step(x, u)
        }
    }

    /// The states x₀ … x_T reached by applying `controls` from `x0` (x0 included).
    pub fn rollout<T: Scalar>(
        &self,
        x0: &State<T>,
        controls: &[Control<T>; HORIZON],
    ) -> [State<T>; HORIZON + 1] {
        let mut states = [*x0; HORIZON + 1];
        for t in 0..HORIZON {
            states[t + 1] = self.step(&states[t], &controls[t]);
        }
        states
    }

    /// Φ(ξ) of a human trajectory beside the other car's (both x₀ … x_T) (eqs. 3–4).
    pub fn features<T: Scalar>(
        &self,
        human: &[State<T>; HORIZON + 1],
        other: &[State<T>; HORIZON + 1],
    ) -> Features<T> {
        match self.model {
            WorldModel::Paper => {
                let f = features::trajectory_features(&self.road, &human[1..], &other[1..]);
                pad(&f)
            }
            WorldModel::Road => pad(&road_features::trajectory_features(
                &self.road,
                self.roughness,
                self.features_ahead,
                human,
                other,
            )),
            WorldModel::RoadSix => {
                let f = road_features::trajectory_features(
                    &self.road,
                    self.roughness,
                    self.features_ahead,
                    human,
                    other,
                );
                let first: [T; road_features::ROAD6_FEATURES] = std::array::from_fn(|i| f[i]);
                pad(&first)
            }
        }
    }

    /// Φ(ξ) of the human car driving `human_controls` from `human_start` beside the other car's
    /// states `other` (x₀ … x_T).
    pub fn trajectory_features<T: Scalar>(
        &self,
        human_start: &State<T>,
        human_controls: &[Control<T>; HORIZON],
        other: &[State<T>; HORIZON + 1],
    ) -> Features<T> {
        self.features(&self.rollout(human_start, human_controls), other)
    }
}

/// A feature vector of a world with `N` ≤ [`FEATURE_DIM`] features, zero-padded.
#[inline]
pub fn pad<T: Scalar, const N: usize>(f: &[T; N]) -> Features<T> {
    std::array::from_fn(|i| if i < N { f[i] } else { lift::<T>(0.0) })
}

/// A world's weight signs, zero-padded to the capacity.
pub fn pad_signs<const N: usize>(s: &[i8; N]) -> [i8; FEATURE_DIM] {
    std::array::from_fn(|i| if i < N { s[i] } else { 0 })
}

/// The real part of a scalar (the value without derivatives).
#[inline]
pub fn value<T: Scalar>(x: T) -> f64 {
    num_dual::DualStruct::re(&x)
}
