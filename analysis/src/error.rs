//! Errors of the analyses: one [`Error`] enum whose variant says what kind of failure it is (a
//! front end maps it to an exit code or an exception class), each carrying a one-line
//! [`Message`].
//!
//! A message may refer to an input of the analysis ([`Ref`]: a parameter override, the time
//! step, a map axis, ...). Front ends name inputs their own way — the command line by its flags
//! (`--dt`), a Python binding by its keyword arguments — so a message keeps such references
//! symbolic and is rendered with the front end's names ([`Message::render`]); `Display` uses the
//! library's own names ([`Ref::name`]).

use std::fmt;

/// An input of an analysis that a message refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Ref {
    /// A parameter override `name = value`.
    Set,
    /// A parameter file.
    Params,
    /// The horizontal axis of a map.
    X,
    /// The vertical axis of a map.
    Y,
    /// The axis of a one-parameter sweep.
    Param,
    /// The parameter axis of an ensemble of time histories.
    Ensemble,
    /// End time of a time history (s).
    TEnd,
    /// Time step of a time history (s).
    Dt,
    /// Integration method.
    Method,
    /// Relative tolerance of the adaptive integrator.
    Rtol,
    /// Absolute tolerance of the adaptive integrator.
    Atol,
    /// Decimation of the written time history.
    Every,
    /// A start perturbation `state = size`.
    Perturb,
    /// The amplitude of a mode-shape start.
    ModeAmplitude,
    /// The growth-fit window.
    FitWindow,
    /// The time-history columns.
    Output,
    /// How many modes to differentiate (eigenvalue sensitivities).
    Modes,
    /// Where a user finds the list of a model's parameters.
    ParamList,
    /// The shooting segments of a limit-cycle branch.
    Segments,
    /// The fewest RK4 steps per period of a limit cycle.
    StepsPerPeriod,
    /// The most RK4 steps per period of a limit cycle.
    MaxStepsPerPeriod,
    /// The most points of a limit-cycle branch.
    MaxPoints,
    /// The amplitude of a limit cycle's start orbit.
    Amplitude,
    /// How a limit-cycle branch starts.
    CycleStart,
}

impl Ref {
    /// The library's name of the input (the field or argument it comes from).
    pub fn name(self) -> &'static str {
        match self {
            Ref::Set => "set",
            Ref::Params => "params",
            Ref::X => "x",
            Ref::Y => "y",
            Ref::Param => "param",
            Ref::Ensemble => "ensemble",
            Ref::TEnd => "t_end",
            Ref::Dt => "dt",
            Ref::Method => "method",
            Ref::Rtol => "rtol",
            Ref::Atol => "atol",
            Ref::Every => "every",
            Ref::Perturb => "perturb",
            Ref::ModeAmplitude => "mode_amplitude",
            Ref::FitWindow => "fit_window",
            Ref::Output => "output",
            Ref::Modes => "modes",
            Ref::ParamList => "the model's parameter list",
            Ref::Segments => "segments",
            Ref::StepsPerPeriod => "steps_per_period",
            Ref::MaxStepsPerPeriod => "max_steps_per_period",
            Ref::MaxPoints => "max_points",
            Ref::Amplitude => "amplitude",
            Ref::CycleStart => "start",
        }
    }
}

/// One piece of a [`Message`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Part {
    Text(String),
    Ref(Ref),
}

impl From<&str> for Part {
    fn from(s: &str) -> Part {
        Part::Text(s.to_string())
    }
}
impl From<String> for Part {
    fn from(s: String) -> Part {
        Part::Text(s)
    }
}
impl From<&String> for Part {
    fn from(s: &String) -> Part {
        Part::Text(s.clone())
    }
}
impl From<Ref> for Part {
    fn from(r: Ref) -> Part {
        Part::Ref(r)
    }
}

/// One-line text with symbolic references to inputs ([`Ref`]).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Message {
    parts: Vec<Part>,
}

/// Build a [`Message`] from pieces: `&str`, `String` or [`Ref`] values.
///
/// ```
/// use squeal_analysis::{msg, Ref};
/// let m = msg![Ref::Dt, " `0`: expected a time step > 0 (s)"];
/// assert_eq!(m.to_string(), "dt `0`: expected a time step > 0 (s)");
/// assert_eq!(m.render(&|r| format!("--{}", r.name())), "--dt `0`: expected a time step > 0 (s)");
/// ```
#[macro_export]
macro_rules! msg {
    ($($part:expr),* $(,)?) => {{
        #[allow(unused_mut)]
        let mut m = $crate::Message::default();
        $( m.push($part); )*
        m
    }};
}

impl Message {
    /// Append a piece.
    pub fn push(&mut self, part: impl Into<Part>) {
        match (part.into(), self.parts.last_mut()) {
            (Part::Text(t), Some(Part::Text(last))) => last.push_str(&t),
            (p, _) => self.parts.push(p),
        }
    }

    /// `self` followed by `other`.
    pub fn then(mut self, other: Message) -> Message {
        for p in other.parts {
            self.push(p);
        }
        self
    }

    /// The text with every reference named by `name`, on one line.
    pub fn render(&self, name: &dyn Fn(Ref) -> String) -> String {
        let mut s = String::new();
        for p in &self.parts {
            match p {
                Part::Text(t) => s.push_str(t),
                Part::Ref(r) => s.push_str(&name(*r)),
            }
        }
        fold_lines(&s)
    }

    /// The inputs the message refers to.
    pub fn refs(&self) -> impl Iterator<Item = Ref> + '_ {
        self.parts.iter().filter_map(|p| match p {
            Part::Ref(r) => Some(*r),
            Part::Text(_) => None,
        })
    }
}

impl From<&str> for Message {
    fn from(s: &str) -> Message {
        msg![s]
    }
}
impl From<String> for Message {
    fn from(s: String) -> Message {
        msg![s]
    }
}

impl serde::Serialize for Message {
    /// As its text with the library's names ([`Ref::name`]).
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl fmt::Display for Message {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(&|r| r.name().to_string()))
    }
}

/// Join the non-empty lines of `text` with `"; "` (trimmed), giving a single line.
pub fn fold_lines(text: &str) -> String {
    if !text.contains(['\n', '\r']) {
        return text.to_string();
    }
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// A failed analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A request value outside its allowed range or of the wrong form (a time step ≤ 0, a grid
    /// too large, two map axes over the same parameter).
    #[error("{0}")]
    Request(Message),
    /// Input naming something that does not exist or cannot be used: an unknown parameter,
    /// state or output, an unreadable or invalid parameter file, parameter values that violate
    /// the model's constraints.
    #[error("{0}")]
    Input(Message),
    /// The model has no operating point at the parameters (with the reason found).
    #[error("{0}")]
    NoOperatingPoint(Message),
    /// The analysis itself failed (a solver did not converge, non-finite results).
    #[error("{0}")]
    Analysis(Message),
    /// A receiver of results (a time-history sink) could not take them.
    #[error("{0}")]
    Output(Message),
    /// The progress callback asked to stop.
    #[error("cancelled")]
    Cancelled,
}

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// A request error.
    pub fn request(m: impl Into<Message>) -> Error {
        Error::Request(m.into())
    }
    /// An input error.
    pub fn input(m: impl Into<Message>) -> Error {
        Error::Input(m.into())
    }
    /// An analysis failure.
    pub fn analysis(m: impl Into<Message>) -> Error {
        Error::Analysis(m.into())
    }

    /// The message (`"cancelled"` for [`Error::Cancelled`]).
    pub fn message(&self) -> Message {
        match self {
            Error::Request(m)
            | Error::Input(m)
            | Error::NoOperatingPoint(m)
            | Error::Analysis(m)
            | Error::Output(m) => m.clone(),
            Error::Cancelled => msg!["cancelled"],
        }
    }

    /// The message rendered with the front end's names of the inputs ([`Message::render`]).
    pub fn render(&self, name: &dyn Fn(Ref) -> String) -> String {
        self.message().render(name)
    }

    /// The same error with `context: ` in front of its message (e.g. the grid point).
    pub fn context(self, context: impl Into<Message>) -> Error {
        let wrap = |m: Message| context.into().then(msg![": "]).then(m);
        match self {
            Error::Request(m) => Error::Request(wrap(m)),
            Error::Input(m) => Error::Input(wrap(m)),
            Error::NoOperatingPoint(m) => Error::NoOperatingPoint(wrap(m)),
            Error::Analysis(m) => Error::Analysis(wrap(m)),
            Error::Output(m) => Error::Output(wrap(m)),
            Error::Cancelled => Error::Cancelled,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_render_references_with_the_front_ends_names() {
        let m = msg![Ref::Dt, " `2` is longer than ", Ref::TEnd, " `1`"];
        assert_eq!(m.to_string(), "dt `2` is longer than t_end `1`");
        let flag = |r: Ref| format!("--{}", r.name().replace('_', "-"));
        assert_eq!(m.render(&flag), "--dt `2` is longer than --t-end `1`");
        assert_eq!(m.refs().collect::<Vec<_>>(), [Ref::Dt, Ref::TEnd]);
        let e = Error::input("no such parameter\n\n  `Q`  \n").context("grid point x=1");
        assert_eq!(e.to_string(), "grid point x=1: no such parameter; `Q`");
        assert!(matches!(e, Error::Input(_)));
        assert_eq!(Error::Cancelled.context("x"), Error::Cancelled);
    }
}
