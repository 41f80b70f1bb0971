//! The experiment's figures, as SVG text (plotters' SVG backend; text is left to the viewer's
//! fonts, so nothing is needed at build or run time):
//! - `convergence.svg`: m against queries with a ±1 sd band and the mean's 95 % CI per arm (Fig. 4, left) and the bars
//!   of m at the last query (Fig. 4, middle; feature-space arms lighter beside them: right);
//!   below, relative reward against queries;
//! - `weights.svg`: each weight's distribution before and after, w_true dashed (Figs. 2–3).

use super::curves::{Curve, runs_of};
use super::{Outcome, Plan};
use crate::query::{Method, QuerySpace};
use crate::reward::{Weights, norm};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A plotting failure (plotters reports it as text).
#[derive(Debug, thiserror::Error)]
#[error("cannot draw {figure}: {message}")]
pub struct PlotError {
    pub figure: &'static str,
    pub message: String,
}

fn err(figure: &'static str) -> impl Fn(String) -> PlotError {
    move |message| PlotError { figure, message }
}

const ACTIVE: RGBColor = RGBColor(31, 119, 180);
const NON_ACTIVE: RGBColor = RGBColor(214, 39, 40);
const PLAUSIBLE: RGBColor = RGBColor(0x8e, 0x44, 0xad);
const NON_SYNTHESIS: RGBColor = RGBColor(44, 160, 44);

/// The colour of an arm: by method when the arms form one group, else one per arm.
fn color_of(plan: &Plan, arm: usize) -> RGBColor {
    let a = &plan.arms[arm];
    let base = if plan.is_grouped() {
        let group_index = plan
            .groups()
            .iter()
            .position(|g| *g == a.group())
            .unwrap_or(0);
        // The paper's three methods keep the palette they always had; `plausible` takes
        // colours of its own further along it.
        let paper_methods = [Method::Active, Method::NonActive, Method::NonSynthesis];
        let pick = match paper_methods.iter().position(|m| *m == a.method()) {
            Some(i) => group_index * paper_methods.len() + i,
            None => 50 + group_index,
        };
        let c = Palette99::pick(pick).to_rgba();
        RGBColor(c.0, c.1, c.2)
    } else {
        match a.method() {
            Method::Active => ACTIVE,
            Method::NonActive => NON_ACTIVE,
            Method::NonSynthesis => NON_SYNTHESIS,
            Method::Plausible => PLAUSIBLE,
        }
    };
    match a.space() {
        QuerySpace::Trajectories => base,
        QuerySpace::Features => lighten(base),
    }
}

fn lighten(c: RGBColor) -> RGBColor {
    let l = |x: u8| (x as f64 + (255.0 - x as f64) * 0.55) as u8;
    RGBColor(l(c.0), l(c.1), l(c.2))
}

/// The label of an arm in legends and on bars.
pub fn label(plan: &Plan, arm: usize) -> String {
    let a = &plan.arms[arm];
    if plan.is_grouped() {
        format!("{} {} {}", a.setting, a.teacher, a.method_label())
    } else {
        a.method_label()
    }
}

/// `convergence.svg`.
pub fn convergence_svg(plan: &Plan, curves: &[Curve]) -> Result<String, PlotError> {
    let e = err("convergence.svg");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1400, 1000)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let (top, bottom) = root.split_vertically(560);
        let (left, right) = top.split_horizontally(860);
        draw_lines(&left, plan, curves).map_err(|x| e(x.to_string()))?;
        draw_bars(&right, plan, curves).map_err(|x| e(x.to_string()))?;
        let (rel, prior) = bottom.split_horizontally(860);
        let worst =
            "Relative reward of the posterior mean (mean ± 1 sd over runs; 1 = drives as w_true)";
        draw_relative(&rel, plan, curves, worst, |c| &c.relative).map_err(|x| e(x.to_string()))?;
        let against_prior = "Against the prior (0 = a guess, 1 = w_true)";
        draw_relative(&prior, plan, curves, against_prior, |c| &c.relative_prior)
            .map_err(|x| e(x.to_string()))?;
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// A chart of the convergence figure (queries on x).
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One arm's mean curve, with its legend entry.
fn mean_line(
    chart: &mut Chart<'_, '_>,
    points: impl IntoIterator<Item = (f64, f64)>,
    color: RGBColor,
    name: String,
) -> DrawResult {
    chart
        .draw_series(LineSeries::new(points, color.stroke_width(2)))?
        .label(name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    Ok(())
}

/// The legend box, lower right.
fn legend_box<'a>(chart: &mut Chart<'a, 'a>) -> DrawResult {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

fn draw_lines(area: &DrawingArea<SVGBackend, Shift>, plan: &Plan, curves: &[Curve]) -> DrawResult {
    let trajectory_arms: Vec<&Curve> = curves
        .iter()
        .filter(|c| plan.arms[c.arm].space() == QuerySpace::Trajectories && c.runs > 0)
        .collect();
    let mut chart = ChartBuilder::on(area)
        .caption(
            "Alignment m against queries (mean; ± 1 sd and, darker, its 95 % CI over runs)",
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(0f64..plan.queries as f64, 0f64..1f64)?;
    chart
        .configure_mesh()
        .x_desc("queries answered")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc("m (eq. 18)")
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    for c in &trajectory_arms {
        let color = color_of(plan, c.arm);
        // The light band is ±1 sd over the runs, the darker one the mean's 95 % t-interval.
        let ci = crate::stats::t_half_width(1.0, c.runs, 0.95).unwrap_or(0.0);
        for (width, alpha) in [(1.0, 0.18), (ci, 0.30)] {
            if width == 0.0 {
                continue;
            }
            let upper =
                (0..c.mean.len()).map(|i| ((i + 1) as f64, (c.mean[i] + width * c.sd[i]).min(1.0)));
            let lower = (0..c.mean.len())
                .rev()
                .map(|i| ((i + 1) as f64, (c.mean[i] - width * c.sd[i]).max(0.0)));
            let band: Vec<(f64, f64)> = upper.chain(lower).collect();
            chart.draw_series(std::iter::once(Polygon::new(
                band,
                color.mix(alpha).filled(),
            )))?;
        }
    }
    for c in &trajectory_arms {
        mean_line(
            &mut chart,
            c.mean.iter().enumerate().map(|(i, m)| ((i + 1) as f64, *m)),
            color_of(plan, c.arm),
            format!("{} ({} runs)", label(plan, c.arm), c.runs),
        )?;
    }
    legend_box(&mut chart)
}

/// The lower panels: a relative reward of the posterior mean where it was measured.
fn draw_relative(
    area: &DrawingArea<SVGBackend, Shift>,
    plan: &Plan,
    curves: &[Curve],
    caption: &str,
    of: impl Fn(&Curve) -> &Vec<Option<(f64, f64, f64)>>,
) -> DrawResult {
    let arms: Vec<&Curve> = curves
        .iter()
        .filter(|c| plan.arms[c.arm].space() == QuerySpace::Trajectories && c.runs > 0)
        .collect();
    let points = |c: &Curve| -> Vec<(f64, f64, f64)> {
        of(c)
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.map(|(m, sd, _)| ((i + 1) as f64, m, sd)))
            .collect()
    };
    let lowest = arms
        .iter()
        .flat_map(|c| points(c))
        .map(|p| p.1 - p.2)
        .fold(0.0f64, f64::min)
        .max(-1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(0f64..plan.queries as f64, lowest..1.05f64)?;
    chart
        .configure_mesh()
        .x_desc("queries answered")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc("relative reward")
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    for c in &arms {
        let color = color_of(plan, c.arm);
        let p = points(c);
        chart.draw_series(p.iter().map(|&(x, m, sd)| {
            PathElement::new(vec![(x, m - sd), (x, (m + sd).min(1.05))], color.mix(0.5))
        }))?;
        mean_line(
            &mut chart,
            p.iter().map(|&(x, m, _)| (x, m)),
            color,
            label(plan, c.arm),
        )?;
    }
    legend_box(&mut chart)
}

fn draw_bars(area: &DrawingArea<SVGBackend, Shift>, plan: &Plan, curves: &[Curve]) -> DrawResult {
    // Trajectory arms first, each feature-space arm right after its trajectory twin.
    let mut order: Vec<usize> = Vec::new();
    for (i, a) in plan.arms.iter().enumerate() {
        if a.space() == QuerySpace::Trajectories {
            order.push(i);
            if let Some(j) = plan.arms.iter().position(|b| {
                b.space() == QuerySpace::Features
                    && b.method() == a.method()
                    && b.group() == a.group()
            }) {
                order.push(j);
            }
        }
    }
    for (i, a) in plan.arms.iter().enumerate() {
        if a.space() == QuerySpace::Features && !order.contains(&i) {
            order.push(i);
        }
    }
    let n = order.len().max(1) as i32;
    let names: Vec<String> = order.iter().map(|&i| label(plan, i)).collect();
    let has_features = plan.arms.iter().any(|a| a.space() == QuerySpace::Features);
    let caption = if has_features {
        format!(
            "m after {} queries (lighter: feature-space queries)",
            plan.queries
        )
    } else {
        format!("m after {} queries", plan.queries)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(45)
        .build_cartesian_2d((0..n).into_segmented(), 0f64..1f64)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(WHITE.mix(0.0))
        .x_desc("method")
        .y_desc("m (eq. 18)")
        .x_label_style(("sans-serif", 11))
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => names.get(*i as usize).cloned().unwrap_or_default(),
            _ => String::new(),
        })
        .draw()?;
    for (pos, &arm) in order.iter().enumerate() {
        let c = &curves[arm];
        let (m, sd) = (c.mean[plan.queries - 1], c.sd[plan.queries - 1]);
        if m.is_nan() {
            continue;
        }
        let p = pos as i32;
        let color = color_of(plan, arm);
        let mut bar = Rectangle::new(
            [
                (SegmentValue::Exact(p), 0.0),
                (SegmentValue::Exact(p + 1), m),
            ],
            color.filled(),
        );
        bar.set_margin(0, 0, 10, 10);
        chart.draw_series(std::iter::once(bar))?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![
                (SegmentValue::CenterOf(p), (m - sd).max(0.0)),
                (SegmentValue::CenterOf(p), (m + sd).min(1.0)),
            ],
            BLACK.stroke_width(2),
        )))?;
    }
    Ok(())
}

/// The arm whose samples `weights.svg` shows: the first active trajectory arm, else the first.
pub fn weights_arm(plan: &Plan) -> usize {
    plan.arms
        .iter()
        .position(|a| a.method() == Method::Active && a.space() == QuerySpace::Trajectories)
        .unwrap_or(0)
}

/// The density histogram of `values` in [−1, 1] with `bins` bins.
fn density(values: &[f64], bins: usize) -> Vec<(f64, f64)> {
    let mut counts = vec![0usize; bins];
    for v in values {
        let b = (((v + 1.0) / 2.0) * bins as f64).floor();
        if b.is_finite() {
            counts[(b.max(0.0) as usize).min(bins - 1)] += 1;
        }
    }
    let width = 2.0 / bins as f64;
    let n = values.len().max(1) as f64;
    let mut out = Vec::with_capacity(2 * bins + 2);
    out.push((-1.0, 0.0));
    for (i, c) in counts.iter().enumerate() {
        let h = *c as f64 / (n * width);
        let x0 = -1.0 + i as f64 * width;
        out.push((x0, h));
        out.push((x0 + width, h));
    }
    out.push((1.0, 0.0));
    out
}

fn directions(samples: impl Iterator<Item = Weights>) -> Vec<Weights> {
    samples
        .filter_map(|w| {
            let n = norm(&w);
            (n > 1e-10).then(|| w.map(|x| x / n))
        })
        .collect()
}

/// `weights.svg`.
pub fn weights_svg(plan: &Plan, outcome: &Outcome) -> Result<String, PlotError> {
    let e = err("weights.svg");
    let arm = weights_arm(plan);
    let prior = directions(runs_of(outcome, arm).flat_map(|r| r.prior.iter().copied()));
    let posterior = directions(runs_of(outcome, arm).flat_map(|r| r.posterior.iter().copied()));
    let runs = runs_of(outcome, arm).count();
    let w_true = {
        let w = plan.arms[arm].w_true;
        let n = norm(&w).max(1e-12);
        w.map(|x| x / n)
    };
    let world = &plan.arms[arm].engine.world;
    let names = world.feature_names();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1500, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let root = root
            .titled(
                &format!(
                    "Distribution of each weight of w/‖w‖, before and after {} answers ({}, {} runs pooled)",
                    plan.queries,
                    label(plan, arm),
                    runs
                ),
                ("sans-serif", 20),
            )
            .map_err(|x| e(x.to_string()))?;
        let panels = root.split_evenly((1, names.len()));
        for (k, panel) in panels.iter().enumerate() {
            draw_weight(panel, k, names[k], &prior, &posterior, w_true[k], k == 0)
                .map_err(|x| e(x.to_string()))?;
        }
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

fn draw_weight(
    area: &DrawingArea<SVGBackend, Shift>,
    k: usize,
    name: &str,
    prior: &[Weights],
    posterior: &[Weights],
    truth: f64,
    legend: bool,
) -> DrawResult {
    let bins = 40;
    let before = density(&prior.iter().map(|w| w[k]).collect::<Vec<_>>(), bins);
    let after = density(&posterior.iter().map(|w| w[k]).collect::<Vec<_>>(), bins);
    let top = before
        .iter()
        .chain(&after)
        .map(|p| p.1)
        .fold(1.0f64, f64::max)
        * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(name, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(45)
        .build_cartesian_2d(-1f64..1f64, 0f64..top)?;
    chart
        .configure_mesh()
        .light_line_style(WHITE.mix(0.0))
        .x_desc(format!("w{} / ‖w‖", k + 1))
        .y_desc("density")
        .x_labels(5)
        .draw()?;
    let grey = RGBColor(150, 150, 150);
    chart
        .draw_series(AreaSeries::new(before, 0.0, grey.mix(0.35)).border_style(grey))?
        .label("before (prior)")
        .legend(move |(x, y)| {
            Rectangle::new([(x, y - 5), (x + 20, y + 5)], grey.mix(0.35).filled())
        });
    chart
        .draw_series(AreaSeries::new(after, 0.0, ACTIVE.mix(0.35)).border_style(ACTIVE))?
        .label("after")
        .legend(move |(x, y)| {
            Rectangle::new([(x, y - 5), (x + 20, y + 5)], ACTIVE.mix(0.35).filled())
        });
    chart
        .draw_series(DashedLineSeries::new(
            vec![(truth, 0.0), (truth, top)],
            6,
            4,
            BLACK.stroke_width(2),
        ))?
        .label("w_true")
        .legend(|(x, y)| {
            PathElement::new(
                vec![(x, y), (x + 8, y), (x + 12, y), (x + 20, y)],
                BLACK.stroke_width(2),
            )
        });
    if legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_integrates_to_one() {
        let v: Vec<f64> = (0..1000)
            .map(|i| -0.999 + 1.998 * i as f64 / 999.0)
            .collect();
        let d = density(&v, 20);
        let area: f64 = d
            .windows(2)
            .map(|w| (w[1].0 - w[0].0) * w[0].1.min(w[1].1))
            .sum();
        assert!((area - 1.0).abs() < 1e-9, "{area}");
    }
}
