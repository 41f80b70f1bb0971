//! drivepref: learn how a person wants a car to drive from their answers to "A or B?".
//!
//! An implementation of Sadigh, Dragan, Sastry & Seshia, *Active Preference-Based Learning of
//! Reward Functions*, RSS 2017. The engine is [`elicit::Elicitation`]; every face drives it:
//! the [`tui`], the headless [`oracle`], [`session`] replay and the [`experiment`] runner. The
//! binary only parses the command line and calls them.
//!
//! Layers, lowest first: [`world`] (dynamics, road, features), [`reward`] (answer model,
//! posterior, sampler, metric), [`optim`] and [`plan`], [`query`] (synthesis, baselines,
//! acquisitions), [`teacher`], [`elicit`] (the loop), [`oracle`] (a simulated user driving the
//! loop), [`session`] (journals), [`likert`], [`experiment`], [`tui`]; [`config`] checks what
//! they are given, with [`range`] and [`input_error`].

// Index loops over small fixed-size arrays read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod config;
pub mod drive;
pub mod elicit;
pub mod experiment;
pub mod input_error;
pub mod likert;
pub mod optim;
pub mod oracle;
pub mod plan;
pub mod plan_check;
pub mod plot_frame;
pub mod query;
pub mod range;
pub mod relative;
pub mod reward;
pub mod rng;
pub mod session;
pub mod setting;
pub mod stats;
pub mod teacher;
pub mod tui;
pub mod tui_settings;
pub mod world;
