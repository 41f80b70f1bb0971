//! The experiment's text outputs: `m.csv` (one row per run and query) and `summary.md` (the
//! paper's table, H1/H2 t-tests with a Bonferroni note, an honest account of active against
//! non-synthesis, and the timings).

use super::curves::{Curve, compare_all_queries, compare_at, paired_over_runs, runs_of};
use super::likert_runs::{RunLikert, mean_with_interval, paired};
use super::{Outcome, Plan};
use crate::query::{Method, QuerySpace};
use crate::stats::{PairedTTest, mean_sd, median, quantile};
use std::fmt::Write as _;
use std::io::{self, Write};

/// What the summary says about how it was made.
#[derive(Clone, Debug, PartialEq)]
pub struct Meta {
    /// The command line, as typed.
    pub command: String,
    /// When the experiment started (UTC, ISO 8601).
    pub started: String,
    /// Logical cores of the machine.
    pub cores: usize,
}

/// `m.csv`: `method,run,seed,query,m,setting,teacher,space,rel,rel_min,rel_prior,rel_prior_min`,
/// one row per finished run and query (m after that answer; run is 1-based; relative reward
/// against the worst and against the prior, mean and minimum over the scenarios, where it was
/// measured, else empty).
pub fn write_csv(plan: &Plan, outcome: &Outcome, out: &mut impl Write) -> io::Result<()> {
    writeln!(
        out,
        "method,run,seed,query,m,setting,teacher,space,rel,rel_min,rel_prior,rel_prior_min"
    )?;
    for r in &outcome.results {
        let arm = &plan.arms[r.arm];
        for (q, m) in r.m.iter().enumerate() {
            let cells = |v: &Vec<Option<(f64, f64)>>| match v.get(q).copied().flatten() {
                Some((mean, min)) => (format!("{mean:.6}"), format!("{min:.6}")),
                None => (String::new(), String::new()),
            };
            let (rel, rel_min) = cells(&r.relative);
            let (prior, prior_min) = cells(&r.relative_prior);
            writeln!(
                out,
                "{},{},{},{},{:.6},{},{},{},{rel},{rel_min},{prior},{prior_min}",
                arm.method().name(),
                r.run + 1,
                r.seed,
                q + 1,
                m,
                csv_field(&arm.setting),
                arm.teacher,
                arm.space().name()
            )?;
        }
    }
    out.flush()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The checkpoints actually reported: those within the run, plus the last query.
pub fn checkpoints(requested: &[usize], queries: usize) -> Vec<usize> {
    let mut c: Vec<usize> = requested
        .iter()
        .copied()
        .filter(|&q| q >= 1 && q <= queries)
        .collect();
    c.push(queries);
    c.sort_unstable();
    c.dedup();
    c
}

/// One comparison the summary tests: arm `active` against arm `other`, in the same group and
/// query space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Comparison {
    pub active: usize,
    pub other: usize,
}

/// Every (active, baseline) pair of arms that share setting, teacher and query space.
pub fn comparisons(plan: &Plan) -> Vec<Comparison> {
    let mut out = Vec::new();
    for (i, a) in plan.arms.iter().enumerate() {
        if a.method() != Method::Active {
            continue;
        }
        for baseline in [Method::NonActive, Method::NonSynthesis] {
            if let Some(j) = plan.arms.iter().position(|b| {
                b.method() == baseline && b.group() == a.group() && b.space() == a.space()
            }) {
                out.push(Comparison {
                    active: i,
                    other: j,
                });
            }
        }
    }
    out
}

fn fmt_p(p: f64) -> String {
    if p.is_nan() {
        "n/a".into()
    } else if p == 0.0 {
        "< 1e-300".into()
    } else if p < 1e-3 {
        format!("{p:.1e}")
    } else {
        format!("{p:.4}")
    }
}

fn fmt_t(t: &PairedTTest) -> String {
    format!("t({}) = {:.3}", t.df, t.t)
}

fn arm_name(plan: &Plan, arm: usize) -> String {
    let a = &plan.arms[arm];
    if plan.is_grouped() {
        format!("{} ({}, {})", a.method_label(), a.setting, a.teacher)
    } else {
        a.method_label()
    }
}

/// The answer after which the summary reports how far m fell (a robustness check: m should
/// not fall once it has risen).
pub const FALL_FROM: usize = 50;

/// How far m fell below its value after answer `from` at any later answer (0 if it never did).
pub fn worst_fall(m: &[f64], from: usize) -> f64 {
    let Some(start) = from.checked_sub(1).and_then(|i| m.get(i)) else {
        return 0.0;
    };
    m[from - 1..].iter().map(|x| start - x).fold(0.0, f64::max)
}

/// `summary.md`.
pub fn summary(
    plan: &Plan,
    outcome: &Outcome,
    curves: &[Curve],
    requested_checkpoints: &[usize],
    meta: &Meta,
) -> String {
    let mut s = String::new();
    let cps = checkpoints(requested_checkpoints, plan.queries);
    write_preamble(&mut s, plan, outcome, meta);
    write_m_table(&mut s, plan, outcome, curves, &cps);
    write_relative_table(&mut s, plan, curves, &cps);
    write_methods_compared(&mut s, plan, outcome, &cps);

    let comps = comparisons(plan);
    if !comps.is_empty() {
        write_t_tests(&mut s, plan, outcome, &comps);
        write_active_vs_non_synthesis(&mut s, plan, outcome, curves, &comps, &cps);
    }

    if outcome.results.iter().any(|r| r.likert.is_some()) {
        write_likert(&mut s, plan, outcome);
    }

    write_both_bad(&mut s, plan, outcome);
    write_timings(&mut s, plan, outcome);
    s
}

/// Each world's w_true, once (arms of a world share it), joined by `; `.
fn world_truths(plan: &Plan) -> String {
    let mut truths: Vec<String> = Vec::new();
    for a in &plan.arms {
        let world = &a.engine.world;
        let d = world.feature_count();
        let line = format!(
            "`{}` world: w_true = ({}), in the order {}",
            world.model.name(),
            a.w_true[..d]
                .iter()
                .map(|x| format!("{x:.4}"))
                .collect::<Vec<_>>()
                .join(", "),
            world.feature_names().join(", ")
        );
        if !truths.contains(&line) {
            truths.push(line);
        }
    }
    truths.join("; ")
}

/// Each setting's learner, once (arms of a setting share it), joined by `; `.
fn setting_learners(plan: &Plan) -> String {
    let mut settings: Vec<String> = Vec::new();
    for a in &plan.arms {
        let e = &a.engine;
        let line = format!(
            "`{}`: update `{}`, acquisition `{}`, M = {} samples",
            a.setting,
            e.model.rule.name(),
            e.synthesis.acquisition.name(),
            e.sampler.samples
        );
        if !settings.contains(&line) {
            settings.push(line);
        }
    }
    settings.join("; ")
}

/// The title, the command, and how the experiment was run: wall time, arms, runs, seeds,
/// queries, each world's w_true, each setting's learner, and an early stop.
fn write_preamble(s: &mut String, plan: &Plan, outcome: &Outcome, meta: &Meta) {
    let w = world_truths(plan);
    let _ = writeln!(s, "# drivepref experiment\n");
    let _ = writeln!(s, "Command: `{}`\n", meta.command);
    let _ = writeln!(
        s,
        "- Started {} (UTC). Wall time **{:.1} s** on {} threads; the machine has {} cores.",
        meta.started,
        outcome.wall.as_secs_f64(),
        outcome.threads,
        meta.cores
    );
    let seeds = if plan.runs == 1 {
        format!("seed {}", plan.seed)
    } else {
        format!("seeds {}–{}", plan.seed, plan.run_seed(plan.runs - 1))
    };
    let _ = writeln!(
        s,
        "- {} arms × {} runs ({seeds}; run r of every arm uses the same seed) × {} queries. \
         {w}.",
        plan.arms.len(),
        plan.runs,
        plan.queries
    );
    let _ = writeln!(
        s,
        "- Settings: {}. m is eq. 18 after each answer. \"disagree\" is the share of answers \
         that differ from the ideal teacher's (sign of w_true·ψ); \"worst fall\" is the largest \
         drop of m below its value after that answer, over runs.",
        setting_learners(plan)
    );
    if outcome.cancelled {
        let _ = writeln!(
            s,
            "- **Stopped early (Ctrl-C)**: {} of {} runs finished; only finished runs are \
             reported.",
            outcome.results.len(),
            plan.total_runs()
        );
    }
}

/// The table of m at the checkpoints: per arm, the share of answers that disagree with the ideal
/// teacher, m's mean ± sd [95 % CI] at each checkpoint, and its worst fall.
fn write_m_table(s: &mut String, plan: &Plan, outcome: &Outcome, curves: &[Curve], cps: &[usize]) {
    let _ = writeln!(
        s,
        "\n## m after {} answers (mean ± sd [95 % confidence interval of the mean, t-based] over \
         the runs)\n",
        join_and(&cps.iter().map(|c| c.to_string()).collect::<Vec<_>>())
    );
    let fall_from = FALL_FROM.min(plan.queries);
    let _ = write!(s, "| setting | teacher | method | runs | disagree |");
    for c in cps {
        let _ = write!(s, " {c} |");
    }
    let _ = write!(s, " worst fall after {fall_from} |");
    let _ = write!(s, "\n| --- | --- | --- | --- | --- |");
    for _ in cps {
        let _ = write!(s, " --- |");
    }
    let _ = write!(s, " --- |");
    let _ = writeln!(s);
    for c in curves {
        let a = &plan.arms[c.arm];
        let answers: usize = runs_of(outcome, c.arm).map(|r| r.m.len()).sum();
        let disagree: usize = runs_of(outcome, c.arm).map(|r| r.disagreements).sum();
        let _ = write!(
            s,
            "| {} | {} | {} | {} | {:.1} % |",
            a.setting,
            a.teacher,
            a.method_label(),
            c.runs,
            100.0 * disagree as f64 / answers.max(1) as f64
        );
        for &q in cps {
            let (m, sd) = (c.mean[q - 1], c.sd[q - 1]);
            if m.is_nan() {
                let _ = write!(s, " — |");
            } else if let Some(h) = crate::stats::t_half_width(sd, c.runs, 0.95) {
                let _ = write!(s, " {m:.3} ± {sd:.3} [{:.3}, {:.3}] |", m - h, m + h);
            } else {
                let _ = write!(s, " {m:.3} ± {sd:.3} |");
            }
        }
        let worst = runs_of(outcome, c.arm)
            .map(|r| worst_fall(&r.m, fall_from))
            .fold(f64::NAN, f64::max);
        let _ = writeln!(s, " {worst:.3} |");
    }
}

/// The table of the relative reward at the checkpoints: per arm, its mean ± sd over runs and
/// its minimum over runs and scenarios.
fn write_relative_table(s: &mut String, plan: &Plan, curves: &[Curve], cps: &[usize]) {
    let at = join_and(&cps.iter().map(|c| c.to_string()).collect::<Vec<_>>());
    let _ = writeln!(
        s,
        "\n## Relative reward after {at} answers (mean ± sd over runs; min over runs and \
         scenarios)\n"
    );
    let _ = writeln!(
        s,
        "r = (R_true(ξ_ŵ) − R_true(ξ_worst)) / (R_true(ξ_true) − R_true(ξ_worst)) in each of \
         the 10 scenarios, ŵ the posterior mean, ξ_worst planned for −w_true, every trajectory \
         by the robust planner (Wilde & Alonso-Mora, 2022): 1 drives as well as the truth.\n"
    );
    write_relative_rows(s, plan, curves, cps, |c| &c.relative);
    let _ = writeln!(
        s,
        "\n## Relative reward against the prior after {at} answers (mean ± sd over runs; min \
         over runs and scenarios)\n\n\
         r_prior = (R_true(ξ_ŵ) − R̄) / (R_true(ξ_true) − R̄), R̄ the mean of R_true over the \
         drives planned for 32 fixed draws from the prior: 0 is no better than knowing \
         nothing, 1 as good as the truth, below 0 worse than a guess.\n"
    );
    write_relative_rows(s, plan, curves, cps, |c| &c.relative_prior);
}

/// The rows of a relative-reward table: per arm, at each checkpoint.
fn write_relative_rows(
    s: &mut String,
    plan: &Plan,
    curves: &[Curve],
    cps: &[usize],
    of: impl Fn(&Curve) -> &Vec<Option<(f64, f64, f64)>>,
) {
    let _ = write!(s, "| setting | teacher | method |");
    for c in cps {
        let _ = write!(s, " {c} |");
    }
    let _ = write!(s, "\n| --- | --- | --- |");
    for _ in cps {
        let _ = write!(s, " --- |");
    }
    let _ = writeln!(s);
    for c in curves {
        let a = &plan.arms[c.arm];
        let _ = write!(
            s,
            "| {} | {} | {} |",
            a.setting,
            a.teacher,
            a.method_label()
        );
        for &q in cps {
            match of(c).get(q - 1).copied().flatten() {
                Some((m, sd, min)) => {
                    let _ = write!(s, " {m:.3} ± {sd:.3} (min {min:.3}) |");
                }
                None => {
                    let _ = write!(s, " — |");
                }
            }
        }
        let _ = writeln!(s);
    }
}

/// Per arm that asked, the share of its queries whose both options are bad drives.
fn write_both_bad(s: &mut String, plan: &Plan, outcome: &Outcome) {
    let _ = writeln!(
        s,
        "\n## Questions between two bad drives\n\nThe share of queries whose both options \
         touch the other car or leave the road (footprints over the continuous motion, as the \
         personas see it; `both_bad` of `oracle`), and the share whose both options do so or \
         carry a warning of the picture, as a person sees them: the body over a painted edge \
         (`() over edge`), on course to touch within a second (`! touch +…s`).\n"
    );
    let _ = writeln!(
        s,
        "| arm | both bad | both bad or warned |\n| --- | --- | --- |"
    );
    for (i, _) in plan.arms.iter().enumerate() {
        let asked: usize = runs_of(outcome, i).map(|r| r.m.len()).sum();
        if asked == 0 {
            continue;
        }
        let bad: usize = runs_of(outcome, i).map(|r| r.both_bad).sum();
        let warned: usize = runs_of(outcome, i).map(|r| r.both_warned).sum();
        let _ = writeln!(
            s,
            "| {} | {:.3} | {:.3} |",
            arm_name(plan, i),
            bad as f64 / asked as f64,
            warned as f64 / asked as f64
        );
    }
}

/// Per arm that asked, the median and 95th percentile of its time per query.
fn write_timings(s: &mut String, plan: &Plan, outcome: &Outcome) {
    let _ = writeln!(
        s,
        "\n## Time per query (sampling + generation, ms, over all runs)\n"
    );
    let _ = writeln!(s, "| arm | median | p95 |\n| --- | --- | --- |");
    for (i, _) in plan.arms.iter().enumerate() {
        let ms: Vec<f64> = runs_of(outcome, i)
            .flat_map(|r| r.ms.iter().copied())
            .collect();
        if ms.is_empty() {
            continue;
        }
        let _ = writeln!(
            s,
            "| {} | {:.1} | {:.1} |",
            arm_name(plan, i),
            median(&ms),
            quantile(&ms, 0.95)
        );
    }
}

/// The Likert phase pooled over runs per arm (Sec. VII): mean ± sd per condition, the one-way
/// ANOVA of rating on condition, and the w* trajectories that break the teacher's hard rules.
fn write_likert(s: &mut String, plan: &Plan, outcome: &Outcome) {
    use crate::likert::{Condition, LikertStats};
    let _ = writeln!(
        s,
        "\n## Likert phase after {} answers (the teacher rates; pooled over runs)\n",
        plan.queries
    );
    let _ = writeln!(
        s,
        "| arm | runs | w* | w1 | w2 | F | df | p | w* − w1 | w* breaking a hard rule | its own plan breaking one | ceiling | regret |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for (i, _) in plan.arms.iter().enumerate() {
        let runs: Vec<_> = runs_of(outcome, i)
            .filter_map(|r| r.likert.as_ref())
            .collect();
        if runs.is_empty() {
            continue;
        }
        let pairs: Vec<(Condition, u8)> = runs
            .iter()
            .flat_map(|l| l.ratings.iter().map(|r| (r.condition, r.rating)))
            .collect();
        let stats = LikertStats::of(&pairs);
        let cell = |c: Condition| {
            let v: Vec<f64> = pairs
                .iter()
                .filter(|(pc, _)| *pc == c)
                .map(|(_, r)| f64::from(*r))
                .collect();
            let (m, sd) = mean_sd(&v);
            format!("{m:.2} ± {sd:.2}")
        };
        let learned: usize = runs
            .iter()
            .map(|l| {
                l.ratings
                    .iter()
                    .filter(|r| r.condition == Condition::Learned)
                    .count()
            })
            .sum();
        let broken: usize = runs.iter().map(|l| l.rules_broken).sum();
        let own: usize = runs.iter().map(|l| l.own_broken).sum();
        let per_run: Vec<RunLikert> = runs.iter().filter_map(|l| RunLikert::of(l)).collect();
        let over_slight: Vec<f64> = per_run.iter().filter_map(|r| r.over_slight).collect();
        let over_slight = mean_with_interval(&over_slight);
        let regrets: Vec<f64> = per_run.iter().filter_map(|r| r.regret).collect();
        let ceiling = ceiling_of(&runs);
        let regret = mean_with_interval(&regrets);
        let (f, df, p) = match (stats.f, stats.df, stats.p) {
            (Some(f), Some((a, b)), Some(p)) => (format!("{f:.1}"), format!("{a},{b}"), fmt_p(p)),
            _ => ("—".into(), "—".into(), "—".into()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {f} | {df} | {p} | {over_slight} | {broken} of {learned} | {own} of {learned} | {ceiling} | {regret} |",
            arm_name(plan, i),
            runs.len(),
            cell(Condition::Learned),
            cell(Condition::Slight),
            cell(Condition::Large),
        );
    }
    let dropped: usize = outcome
        .results
        .iter()
        .filter_map(|r| r.likert.as_ref())
        .map(|l| l.dropped)
        .sum();
    let _ = writeln!(
        s,
        "\nw* is the learned E[w]; w1 and w2 perturb it by 0.1 and 1 times its norm, the noise \
         doubled after every 10 draws until the trajectory differs visibly from w*'s; \
         {dropped} perturbation(s) never did in 30 draws and were not rated. Hard rules: \
         a persona's own (docs/guide.md, \"Personas\"); for any other teacher, no contact. \
         \"Its own plan\": the reward's own best drive (the robust planner's), before a touching \
         best is replaced by the best that keeps clear. Ceiling: a persona's best rating of any \
         drive in each w* item's scenario (`drivepref personas --ceiling`), mean over the items; \
         regret: ceiling − rating given, mean over the w* items. w* − w1: w*'s rating minus w1's \
         in the same scenario. Regret and w* − w1 are a mean over runs of each run's mean, with \
         the 95 % t-based confidence interval over runs (one run's scenarios share its w*)."
    );
    write_likert_compared(s, plan, outcome);
}

/// Arms of a group (the same settings and teacher) compared run by run: run r of every arm has
/// the same seed and scenarios, so the paired t-test over runs is the fair test of a method's
/// Likert phase against another's.
fn write_likert_compared(s: &mut String, plan: &Plan, outcome: &Outcome) {
    let runs_of_arm = |arm: usize| -> Vec<(usize, RunLikert)> {
        runs_of(outcome, arm)
            .filter_map(|r| Some((r.run, RunLikert::of(r.likert.as_ref()?)?)))
            .collect()
    };
    let mut rows = Vec::new();
    for (i, a) in plan.arms.iter().enumerate() {
        let Some(first) = group_first(plan, i) else {
            continue;
        };
        let (x, y) = (runs_of_arm(i), runs_of_arm(first));
        let cell = |t: Option<PairedTTest>| difference_cells(t, 2);
        let (n, learned, p_learned) = cell(paired(&x, &y, |r| Some(r.learned)));
        let (_, over, p_over) = cell(paired(&x, &y, |r| r.over_slight));
        rows.push(format!(
            "| {} | {} | {} − {} | {n} | {learned} | {p_learned} | {over} | {p_over} |",
            a.setting,
            a.teacher,
            a.method_label(),
            plan.arms[first].method_label(),
        ));
    }
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\n## Likert phase: methods compared run by run\n\n\
         Differences of each run's mean (the later arm minus the group's first), with the 95 % \
         t-based confidence interval and the paired t-test over runs. The arms rate the same \
         scenarios, so a persona's regret differs by minus the w* rating's difference.\n\n\
         | setting | teacher | methods | runs | w* rating | p | w* − w1 | p |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows {
        let _ = writeln!(s, "{r}");
    }
}

/// A paired difference as table cells: the number of pairs, "Δ [lo, hi]" (the 95 % t-based
/// interval, `digits` decimals) and p; "—" for each when there is no test.
fn difference_cells(t: Option<PairedTTest>, digits: usize) -> (String, String, String) {
    match t {
        Some(t) => {
            let h = crate::stats::t_half_width(t.sd_diff, t.n, 0.95).unwrap_or(f64::NAN);
            (
                t.n.to_string(),
                format!(
                    "{:+.digits$} [{:+.digits$}, {:+.digits$}]",
                    t.mean_diff,
                    t.mean_diff - h,
                    t.mean_diff + h
                ),
                fmt_p(t.p),
            )
        }
        None => ("—".into(), "—".into(), "—".into()),
    }
}

/// The first arm of `arm`'s group (the same settings and teacher), when it is another arm:
/// the one its method is compared against.
fn group_first(plan: &Plan, arm: usize) -> Option<usize> {
    let group = plan.arms[arm].group();
    plan.arms
        .iter()
        .position(|b| b.group() == group)
        .filter(|&first| first != arm)
}

/// Arms of a group compared run by run at each checkpoint: m and the relative reward against
/// the prior, the later arm minus the group's first (run r of every arm has the same seed).
fn write_methods_compared(s: &mut String, plan: &Plan, outcome: &Outcome, cps: &[usize]) {
    let mut rows = Vec::new();
    for i in 0..plan.arms.len() {
        let Some(first) = group_first(plan, i) else {
            continue;
        };
        for &q in cps {
            let at = q - 1;
            let m = paired_over_runs(outcome, i, first, |r| r.m.get(at).copied());
            let prior = paired_over_runs(outcome, i, first, |r| {
                r.relative_prior.get(at).copied().flatten().map(|x| x.0)
            });
            let (n, dm, pm) = difference_cells(m, 3);
            let (_, dr, pr) = difference_cells(prior, 3);
            let a = &plan.arms[i];
            rows.push(format!(
                "| {} | {} | {} − {} | {q} | {n} | {dm} | {pm} | {dr} | {pr} |",
                a.setting,
                a.teacher,
                a.method_label(),
                plan.arms[first].method_label()
            ));
        }
    }
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\n## Methods compared run by run\n\n\
         m and r_prior of the later arm minus the group's first, paired by run (the same seed), \
         with the 95 % t-based confidence interval and the paired t-test over runs.\n\n\
         | setting | teacher | methods | after | runs | m | p | r_prior | p |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows {
        let _ = writeln!(s, "{r}");
    }
}

/// A persona arm's mean ceiling over its w* items, formatted (— for other teachers).
fn ceiling_of(runs: &[&crate::experiment::LikertRun]) -> String {
    let ceilings: Vec<f64> = runs
        .iter()
        .flat_map(|l| l.ratings.iter())
        .filter(|r| r.condition == crate::likert::Condition::Learned)
        .filter_map(|r| r.ceiling.map(f64::from))
        .collect();
    if ceilings.is_empty() {
        return "—".into();
    }
    format!(
        "{:.2}",
        ceilings.iter().sum::<f64>() / ceilings.len() as f64
    )
}

/// `likert.csv`: one row per rating (arm, run, seed, scenario, condition, rating, the hard
/// rules its trajectory breaks and, for w*, those its own plan breaks, `;`-separated, and a
/// persona's ceiling in the scenario).
pub fn write_likert_csv(plan: &Plan, outcome: &Outcome, out: &mut impl Write) -> io::Result<()> {
    writeln!(
        out,
        "setting,teacher,method,run,seed,scenario,condition,rating,broken,own_broken,ceiling"
    )?;
    for r in &outcome.results {
        let Some(l) = &r.likert else { continue };
        let a = &plan.arms[r.arm];
        for row in &l.ratings {
            let names = |rules: &[crate::teacher::Rule]| {
                let v: Vec<&str> = rules.iter().map(|r| r.name()).collect();
                csv_field(&v.join(";"))
            };
            writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{}",
                csv_field(&a.setting),
                csv_field(&a.teacher.to_string()),
                a.method_label(),
                r.run + 1,
                r.seed,
                csv_field(&row.scenario),
                row.condition.name(),
                row.rating,
                names(&row.broken),
                names(&row.own_broken),
                row.ceiling.map_or(String::new(), |c| c.to_string())
            )?;
        }
    }
    Ok(())
}

fn write_t_tests(s: &mut String, plan: &Plan, outcome: &Outcome, comps: &[Comparison]) {
    let k = comps.len();
    let _ = writeln!(s, "\n## Paired t-tests over (run, query) pairs\n");
    let _ = writeln!(
        s,
        "As in the paper (Sec. VI, \"Results\"): every query of every run is one pair, so 10 runs \
         × 200 queries give t(1999). Two-sided p.\n"
    );
    let _ = writeln!(
        s,
        "| comparison | pairs | mean Δm | t(df) | p | Bonferroni p (×{k}) |\n| --- | --- | --- | --- | --- | --- |"
    );
    for c in comps {
        let name = format!(
            "{} vs {}",
            arm_name(plan, c.active),
            plan.arms[c.other].method_label()
        );
        match compare_all_queries(outcome, c.active, c.other) {
            Some(t) => {
                let _ = writeln!(
                    s,
                    "| {name} | {} | {:+.4} | {} | {} | {} |",
                    t.n,
                    t.mean_diff,
                    fmt_t(&t),
                    fmt_p(t.p),
                    fmt_p((t.p * k as f64).min(1.0))
                );
            }
            None => {
                let _ = writeln!(s, "| {name} | 0 | — | — | — | — |");
            }
        }
    }
    let _ = writeln!(
        s,
        "\nBonferroni: with {k} test{} the family-wise α = 0.05 asks each p to be below {:.4}; \
         the last column is p × {k}, capped at 1.",
        if k == 1 { "" } else { "s" },
        0.05 / k as f64
    );
    let _ = writeln!(
        s,
        "The pairs are not independent (the queries of one run share its posterior), so these \
         p-values overstate the evidence; the per-checkpoint tests over runs below do not share \
         this flaw."
    );
}

fn write_active_vs_non_synthesis(
    s: &mut String,
    plan: &Plan,
    outcome: &Outcome,
    curves: &[Curve],
    comps: &[Comparison],
    cps: &[usize],
) {
    let ns: Vec<&Comparison> = comps
        .iter()
        .filter(|c| plan.arms[c.other].method() == Method::NonSynthesis)
        .collect();
    if ns.is_empty() {
        return;
    }
    let _ = writeln!(s, "\n## Where active stands against non-synthesis\n");
    let _ = writeln!(
        s,
        "Per checkpoint, a paired t-test over runs (two-sided, α = 0.05). The original code ties \
         non-synthesis after 25 queries (reference: 0.856 vs 0.863 at 199).\n"
    );
    for c in ns {
        let space = match plan.arms[c.active].space() {
            QuerySpace::Trajectories => "",
            QuerySpace::Features => " (feature-space queries)",
        };
        let _ = writeln!(s, "{}{space}:", arm_name(plan, c.active));
        for &q in cps {
            let (ma, mb) = (curves[c.active].mean[q - 1], curves[c.other].mean[q - 1]);
            let verdict = match compare_at(outcome, c.active, c.other, q) {
                Some(t) if t.p < 0.05 && t.mean_diff > 0.0 => {
                    format!("**leads** ({}, p = {})", fmt_t(&t), fmt_p(t.p))
                }
                Some(t) if t.p < 0.05 => {
                    format!("**trails** ({}, p = {})", fmt_t(&t), fmt_p(t.p))
                }
                Some(t) => format!(
                    "**ties**: no significant difference ({}, p = {})",
                    fmt_t(&t),
                    fmt_p(t.p)
                ),
                None => "cannot be tested (fewer than 2 paired runs)".into(),
            };
            let _ = writeln!(
                s,
                "- after {q} answers: m = {ma:.3} against {mb:.3} (Δ = {:+.3}); active {verdict}.",
                ma - mb
            );
        }
    }
}

fn join_and(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elicit::EngineConfig;
    use crate::experiment::{LikertRow, LikertRun, RunResult};
    use crate::likert::Condition;

    /// Two methods of one group; the second rates w* one point higher in every run, and its w1
    /// as the first's.
    #[test]
    fn likert_methods_are_compared_run_by_run() {
        let arms = crate::experiment::test_arms(
            &[Method::Active, Method::Plausible],
            &EngineConfig::default(),
        );
        let plan = Plan {
            arms,
            runs: 3,
            queries: 2,
            seed: 1,
            checkpoints: Vec::new(),
            likert: true,
            teacher_timeout: std::time::Duration::from_secs(1),
        };
        let row = |scenario: &str, condition, rating| LikertRow {
            scenario: scenario.into(),
            condition,
            rating,
            broken: Vec::new(),
            own_broken: Vec::new(),
            ceiling: None,
        };
        let result = |arm: usize, run: usize, base: u8| RunResult {
            arm,
            run,
            seed: 1 + run as u64,
            m: vec![0.5, 0.6 + 0.1 * arm as f64 + 0.01 * run as f64],
            relative: vec![None, None],
            relative_prior: vec![None, Some((0.5 + 0.2 * arm as f64 - 0.1 * run as f64, 0.0))],
            ms: vec![1.0, 1.0],
            disagreements: 0,
            both_bad: 0,
            both_warned: 0,
            prior: Vec::new(),
            posterior: Vec::new(),
            likert: Some(LikertRun {
                ratings: vec![
                    row("a", Condition::Learned, base + arm as u8),
                    row("a", Condition::Slight, base),
                    row("b", Condition::Learned, base + 1 + arm as u8),
                ],
                rules_broken: 0,
                own_broken: 0,
                dropped: 0,
            }),
        };
        let outcome = Outcome {
            results: (0..2)
                .flat_map(|arm| (0..3).map(move |run| result(arm, run, 3 + run as u8)))
                .collect(),
            cancelled: false,
            wall: std::time::Duration::from_secs(1),
            threads: 1,
            failure: None,
        };
        let mut s = String::new();
        write_likert(&mut s, &plan, &outcome);
        let compared = s
            .split("## Likert phase: methods compared run by run")
            .nth(1)
            .expect("the comparison section");
        // w*'s mean rating: +1 in every run (t = ∞, p = 0); w* − w1 in scenario a: 0 for the
        // first arm, 1 for the second.
        assert!(
            compared.contains(
                "| test | ideal | plausible − active | 3 | +1.00 [+1.00, +1.00] | < 1e-300 | \
                 +1.00 [+1.00, +1.00] | < 1e-300 |"
            ),
            "{compared}"
        );
        // The first arm's w* − w1 is 0 in every run; regret is undefined without a ceiling.
        assert!(
            s.contains("| 0.00 [0.00, 0.00] | 0 of 6 | 0 of 6 | — | — |"),
            "{s}"
        );
        // m and r_prior run by run: +0.1 and +0.2 in every run after answer 2; r_prior was
        // not measured after answer 1.
        let mut m = String::new();
        write_methods_compared(&mut m, &plan, &outcome, &[1, 2]);
        assert!(
            m.contains(
                "| test | ideal | plausible − active | 2 | 3 | +0.100 [+0.100, +0.100] | \
                 < 1e-300 | +0.200 [+0.200, +0.200] | < 1e-300 |"
            ),
            "{m}"
        );
        assert!(
            m.contains("| plausible − active | 1 | 3 | +0.000 [+0.000, +0.000] | 1.0000 | — | — |"),
            "{m}"
        );
    }

    #[test]
    fn checkpoints_keep_the_last_query() {
        assert_eq!(checkpoints(&[25, 50, 100], 200), [25, 50, 100, 200]);
        assert_eq!(checkpoints(&[25, 50, 100], 10), [10]);
        assert_eq!(checkpoints(&[10, 20, 200], 200), [10, 20, 200]);
        assert_eq!(
            join_and(&["a".into(), "b".into(), "c".into()]),
            "a, b and c"
        );
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert!((worst_fall(&[0.1, 0.5, 0.4, 0.45, 0.2, 0.6], 2) - 0.3).abs() < 1e-12);
        assert_eq!(worst_fall(&[0.1, 0.5, 0.6], 2), 0.0);
        assert_eq!(worst_fall(&[0.1], 2), 0.0);
    }
}
