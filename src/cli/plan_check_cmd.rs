//! `drivepref plan-check`: how often the planner reaches the best of 64 random starts.

use super::CliError;
use super::common::{EngineArgs, OracleOverrides, resolve};
use clap::Args;
use drivepref::input_error::InputError;
use drivepref::plan_check::{REFERENCE_STARTS, plan_check};
use drivepref::world::{World, WorldModel};
use std::io::Write;

#[derive(Args, Debug)]
pub struct PlanCheckArgs {
    /// World to check: road or paper (default: the config's world.model, road).
    #[arg(long, value_name = "MODEL")]
    world: Option<String>,
    /// Random unit weight vectors, each planned in every one of the 10 scenarios.
    #[arg(long, value_name = "N", default_value_t = 20)]
    weights: usize,
    /// One JSON object instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    engine: EngineArgs,
}

pub fn run(args: &PlanCheckArgs) -> Result<i32, CliError> {
    let cfg = resolve(&args.engine, &OracleOverrides::default(), false)?;
    let model = match &args.world {
        Some(name) => WorldModel::parse(name).ok_or_else(|| {
            InputError::flag(
                "--world",
                format!("unknown world `{name}`: expected road or paper"),
            )
        })?,
        None => cfg.engine.world.model,
    };
    if args.weights == 0 || args.weights > 10_000 {
        return Err(InputError::flag("--weights", "must be in 1..=10000").into());
    }
    let world = World {
        model,
        ..cfg.engine.world.clone()
    };
    let report = plan_check(
        &world,
        &world.bounds(),
        &drivepref::config::Config::scenarios_of(model, drivepref::session::FORMAT_VERSION),
        args.weights,
        cfg.engine.seed,
        &cfg.engine.synthesis.planner,
    );
    let mut out = std::io::stdout().lock();
    let r = if args.json {
        writeln!(out, "{}", serde_json::json!({ "plan_check": report }))
    } else {
        writeln!(
            out,
            "{} (scenario, w) pairs; best of {REFERENCE_STARTS} random starts as the reference",
            report.pairs
        )
        .and_then(|_| {
            writeln!(
                out,
                "one start from zero controls: within={:.3}; robust planner better than the \
                 reference in {:.3}; worst gap {:.2e} of R(best) - R(worst); p95_ms={:.1}",
                report.zero_start_within, report.better, report.worst_gap, report.p95_ms
            )
        })
        .and_then(|_| {
            writeln!(
                out,
                "plan-check: world={} pairs={} within={:.3} median_ms={:.1}",
                report.world, report.pairs, report.within, report.median_ms
            )
        })
    };
    r.map_err(super::output_error)?;
    Ok(0)
}
