//! A teacher at work in one run: answers queries and rates Likert items, in-process or through an
//! external process.

use super::exec::{ExecTeacher, Silence};
use super::persona::Rule;
use super::{Seen, Teacher, protocol};
use crate::likert::LikertItem;
use crate::query::Query;
use crate::relative::RelativeReference;
use crate::reward::{Answer, Weights};
use crate::rng::Stream;
use crate::world::World;
use std::time::Duration;

/// A teacher failed to answer: one line naming the question and what was received.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct TeacherError(pub String);

/// The teacher of one run.
pub struct Teaching {
    teacher: Teacher,
    process: Option<ExecTeacher>,
}

/// What the run will ask, told to an external teacher in its `hello`.
#[derive(Clone, Copy, Debug)]
pub struct TeachingPlan {
    pub queries: usize,
    pub likert: bool,
    /// How long to wait for each reply of an external teacher.
    pub timeout: Duration,
}

impl Teaching {
    /// Start `teacher` (an external one is spawned and greeted).
    pub fn start(
        teacher: &Teacher,
        world: &World,
        plan: TeachingPlan,
    ) -> Result<Self, TeacherError> {
        let process = match teacher {
            Teacher::Exec(cmd) => {
                let mut p = ExecTeacher::start(cmd, plan.timeout).map_err(|e| {
                    TeacherError(format!("teacher `exec:{cmd}`: cannot start: {e}"))
                })?;
                let hello = protocol::hello(world, plan.queries, plan.likert).to_string();
                p.send(&hello)
                    .map_err(|s| TeacherError(format!("teacher `exec:{cmd}`: hello: {s}")))?;
                Some(p)
            }
            _ => None,
        };
        Ok(Teaching {
            teacher: teacher.clone(),
            process,
        })
    }

    pub fn teacher(&self) -> &Teacher {
        &self.teacher
    }

    fn fail(&self, what: &str, why: impl std::fmt::Display) -> TeacherError {
        TeacherError(format!("teacher `{}`: {what}: {why}", self.teacher))
    }

    /// An external teacher's reply to `what`, read by `parse`; else the error line naming what
    /// was received and the `shape` expected.
    fn read_reply<T>(
        &self,
        what: &str,
        reply: Result<String, Silence>,
        parse: impl Fn(&str) -> Option<T>,
        shape: &str,
    ) -> Result<T, TeacherError> {
        let line = reply.map_err(|silence| self.fail(what, silence))?;
        parse(&line).ok_or_else(|| {
            let received = protocol::quoted(&line);
            self.fail(what, format!("received {received}, expected {shape}"))
        })
    }

    /// The answer to query number `index` (1-based).
    pub fn answer(
        &mut self,
        world: &World,
        w_true: &Weights,
        index: usize,
        query: &Query,
        rng: &mut Stream,
    ) -> Result<Answer, TeacherError> {
        let what = format!("query {index}");
        let Some(process) = self.process.as_mut() else {
            return Ok(self.teacher.answer(world, w_true, query, rng));
        };
        let Some(message) = protocol::query(world, index, query) else {
            return Err(self.fail(&what, "has no trajectories to show (a feature-space query)"));
        };
        let reply = process.ask(&message.to_string());
        self.read_reply(&what, reply, protocol::parse_answer, protocol::ANSWER_SHAPE)
    }

    /// The rating 1 … 7 of Likert item `number` (1-based) of `of`. The paper's teachers rate by
    /// the relative reward r of the item under w_true: 1 + 6r, rounded.
    pub fn rate(
        &mut self,
        world: &World,
        number: usize,
        of: usize,
        item: &LikertItem,
        reference: &RelativeReference,
        rng: &mut Stream,
    ) -> Result<u8, TeacherError> {
        let what = format!("Likert item {number}");
        if let Some(process) = self.process.as_mut() {
            let reply = process.ask(&protocol::likert(number, of, item).to_string());
            return self.read_reply(&what, reply, protocol::parse_rating, protocol::RATING_SHAPE);
        }
        if let Teacher::Persona(p) = self.teacher {
            return Ok(p.rate(&seen(world, item), rng));
        }
        let r = reference
            .relative_of(&item.scenario.name, &item.controls)
            .ok_or_else(|| {
                self.fail(
                    &what,
                    format!("scenario `{}` has no reference", item.scenario.name),
                )
            })?;
        Ok((1.0 + 6.0 * r.clamp(0.0, 1.0)).round() as u8)
    }

    /// The hard rules `item` breaks: a persona's own; for any other teacher, contact.
    pub fn broken_rules(&self, world: &World, item: &LikertItem) -> Vec<Rule> {
        self.rules_broken_by(&seen(world, item))
    }

    /// The hard rules the human car's `human` trajectory beside `other` breaks, as
    /// [`Teaching::broken_rules`] judges them.
    pub fn broken_rules_of(
        &self,
        world: &World,
        human: &crate::world::Trajectory,
        other: &crate::world::Trajectory,
    ) -> Vec<Rule> {
        self.rules_broken_by(&Seen::watch(&world.road, &human.states, &other.states))
    }

    /// The persona teaching, if it is one.
    pub fn persona(&self) -> Option<super::Persona> {
        match self.teacher {
            Teacher::Persona(p) => Some(p),
            _ => None,
        }
    }

    fn rules_broken_by(&self, seen: &Seen) -> Vec<Rule> {
        match self.teacher {
            Teacher::Persona(p) => p.broken(seen),
            _ => [Rule::NoContact]
                .into_iter()
                .filter(|r| r.broken_by(seen))
                .collect(),
        }
    }

    /// Tell an external teacher that nothing more will be asked, let it exit, and stop its
    /// process group. A line it wrote unasked (a second reply to the last request, or anything
    /// after `end`) is an error.
    pub fn finish(mut self) -> Result<(), TeacherError> {
        let Some(p) = self.process.as_mut() else {
            return Ok(());
        };
        let ended = p.finish(&protocol::end().to_string());
        ended.map_err(|s| self.fail("end", s))
    }
}

fn seen(world: &World, item: &LikertItem) -> Seen {
    Seen::watch(&world.road, &item.human.states, &item.other.states)
}
