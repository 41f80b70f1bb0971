//! The external-teacher round trip: one query sent to an `exec:` teacher and its answer read
//! back (serializing both cars' states at every step, the pipe both ways, parsing the reply),
//! against the in-process ideal teacher's answer to the same query. The teacher is a minimal
//! Python echo (its own thinking time is not drivepref's), or `sh` without Python. Run with
//! `cargo bench --bench teacher`; docs/results.md, "Speed", quotes the medians.

use criterion::{Criterion, criterion_group, criterion_main};
use drivepref::config::default_w_true;
use drivepref::query::{Query, random_vars};
use drivepref::rng::{Purpose, Stream};
use drivepref::teacher::{Teacher, Teaching, TeachingPlan};
use drivepref::world::World;
use std::hint::black_box;
use std::time::Duration;

const PYTHON_ECHO: &str = "python3 -u -c 'import sys\n\
for line in sys.stdin:\n    \
if \"\\\"query\\\"\" in line: print(\"{\\\"answer\\\": \\\"A\\\"}\", flush=True)'";
const SH_ECHO: &str = "while read -r l; do case \"$l\" in *'\"type\":\"query\"'*) echo '{\"answer\":\"A\"}';; esac; done";

fn has_python() -> bool {
    std::process::Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

fn round_trip(c: &mut Criterion) {
    let world = World::road();
    let w_true = default_w_true(world.model);
    let mut rng = Stream::new(1, Purpose::Query, 0);
    let vars = random_vars(&world.bounds(), &mut rng);
    let query = Query::new(&world, &vars, 0.0, "bench");
    let plan = TeachingPlan {
        queries: usize::MAX,
        likert: false,
        timeout: Duration::from_secs(30),
    };
    let (name, echo) = if has_python() {
        ("python echo", PYTHON_ECHO)
    } else {
        ("sh echo", SH_ECHO)
    };
    let mut group = c.benchmark_group("teacher");
    let mut ideal = Teaching::start(&Teacher::Ideal, &world, plan).expect("ideal");
    group.bench_function("in-process ideal", |b| {
        b.iter(|| ideal.answer(&world, &w_true, 1, black_box(&query), &mut rng))
    });
    let exec = Teacher::Exec(echo.to_string());
    let mut external = Teaching::start(&exec, &world, plan).expect("spawn the echo teacher");
    group.bench_function(format!("exec round trip ({name})"), |b| {
        b.iter(|| {
            external
                .answer(&world, &w_true, 1, black_box(&query), &mut rng)
                .expect("an answer")
        })
    });
    group.finish();
    external.finish().expect("the teacher ends cleanly");
}

criterion_group! {
    name = teacher;
    config = Criterion::default().sample_size(50);
    targets = round_trip
}
criterion_main!(teacher);
