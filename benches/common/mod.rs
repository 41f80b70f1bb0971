//! What the benchmarks share.

use drivepref::config::default_w_true;
use drivepref::elicit::{Elicitation, EngineConfig};
use drivepref::oracle;
use drivepref::reward::Posterior;
use drivepref::teacher::{Teacher, Teaching, TeachingPlan};

/// An elicitation holding `n` answers of the ideal teacher to the config's own queries (its
/// method's), with the world's default w_true.
pub fn elicitation_after(cfg: &EngineConfig, n: usize) -> Elicitation {
    let mut e = Elicitation::new(cfg.clone());
    let mut teacher = Teaching::start(
        &Teacher::Ideal,
        &cfg.world,
        TeachingPlan {
            queries: n,
            likert: false,
            timeout: std::time::Duration::from_secs(30),
        },
    )
    .expect("in-process teacher");
    let _ = oracle::run(
        &mut e,
        &mut teacher,
        &mut drivepref::session::NullLog,
        &oracle::Run {
            w_true: &default_w_true(cfg.world.model),
            queries: n,
            already_shown: None,
            relative: None,
        },
        |_, _| std::ops::ControlFlow::Continue(()),
    );
    e
}

/// The posterior of [`elicitation_after`].
pub fn posterior_after(cfg: &EngineConfig, n: usize) -> Posterior {
    elicitation_after(cfg, n).posterior().clone()
}
