//! The procedure's discrete events, set by the motion that causes them: a guided segment's
//! [`Segment::event_at_end`](crate::steps::Segment) (the grasp's descent grips, the break's
//! bend breaks) or a step plan's [`StepPlan::event_at_end`](crate::steps::StepPlan) (the
//! release lets go), timed where that motion ends.

use std::fmt;

/// What happens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// The tool grips the swab's handle.
    SuctionOn,
    /// The shaft breaks at the break point.
    Break,
    /// The tool lets go of what it holds.
    SuctionOff,
}

impl EventKind {
    /// The name written to `/events`.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::SuctionOn => "suction_on",
            EventKind::Break => "break",
            EventKind::SuctionOff => "suction_off",
        }
    }

    /// The procedure's description of the event.
    pub fn description(self) -> &'static str {
        match self {
            EventKind::SuctionOn => "the tool grips the swab's handle",
            EventKind::Break => "the shaft breaks at the break point; the tip part stays in the tube",
            EventKind::SuctionOff => "the tool lets go of what it holds",
        }
    }
}

impl fmt::Display for EventKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A discrete event of the procedure at its time.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub kind: EventKind,
    /// Time from the schedule's start (s).
    pub t: f64,
    pub description: String,
}

impl Event {
    /// The event with its kind's description.
    pub fn new(kind: EventKind, t: f64) -> Self {
        Self { kind, t, description: kind.description().to_string() }
    }
}
