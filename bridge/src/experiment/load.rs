//! Reading an experiment file: TOML with spans, every section checked against its schema, the world's
//! and learner's parameters resolved by their registry entries, and the whole tried once (the world and
//! learner built) so a bad value is reported at its line before any run starts.

use super::config::{Body, Choice, Experiment, Kind};
use super::error::ExperimentError;
use super::registry;
use super::source::Source;
use crate::learn::LearnError;
use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;
use toml::de::{DeTable, DeValue, ValueDeserializer};

/// The largest experiment file read (a file this big is not an experiment).
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Seed of the trial build that checks the world's and learner's parameters at load time.
const TRIAL_SEED: u64 = 0;

/// Read and check the experiment file at `path`.
pub fn load_file(path: &Path) -> Result<Experiment, ExperimentError> {
    let text = read_bounded(path)?;
    load_str(&text, &path.display().to_string())
}

/// Read a text file of at most [`MAX_FILE_BYTES`].
pub fn read_bounded(path: &Path) -> Result<String, ExperimentError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(ExperimentError::io("reading", path))?;
    let mut text = String::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(ExperimentError::io("reading", path))?;
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(ExperimentError::Io {
            what: "reading",
            path: path.into(),
            source: std::io::Error::other(format!(
                "larger than {MAX_FILE_BYTES} bytes: not an experiment file"
            )),
        });
    }
    Ok(text)
}

/// Check an experiment given as text; `origin` names it in messages.
pub fn load_str(text: &str, origin: &str) -> Result<Experiment, ExperimentError> {
    let src = Source { text, origin };
    let root = DeTable::parse(text).map_err(|e| src.toml_error(&e))?;
    let span = root.span();
    let mut table = root.into_inner();
    let world = take_choice(&src, &mut table, "world", &span)?;
    let learner = take_choice(&src, &mut table, "learner", &span)?;
    let body = Body::deserialize(ValueDeserializer::from(Spanned::new(
        span,
        DeValue::Table(table),
    )))
    .map_err(|e| src.toml_error(&e))?;

    let (world_params, learner_params) = if body.kind == Kind::OnDevice {
        // The world is wired to the board and the learner runs on it: their own registries.
        let table = |rest: ValueDeserializer<'_>| toml::Table::deserialize(rest).map_err(|e| src.toml_error(&e));
        let (w, l) = (table(world.rest)?, table(learner.rest)?);
        super::on_device::resolve_params(&world.name, w, &learner.name, l).map_err(|message| {
            src.error(world.name_span.clone(), Some("world / learner".into()), message, "see experiments/README.md")
        })?
    } else {
        let world_entry = registry::world(&world.name).ok_or_else(|| {
            src.error(
                world.name_span.clone(),
                Some("world.name".into()),
                format!("no world is called `{}`", world.name),
                &format!("use one of {}", registry::world_names()),
            )
        })?;
        let world_params = world_entry
            .resolve(world.rest)
            .map_err(|e| src.toml_error(&e))?;
        let learner_entry = registry::learner(&learner.name).ok_or_else(|| {
            src.error(
                learner.name_span.clone(),
                Some("learner.name".into()),
                format!("no learner is called `{}`", learner.name),
                &format!("use one of {}", registry::learner_names()),
            )
        })?;
        let learner_params = learner_entry
            .resolve(learner.rest)
            .map_err(|e| src.toml_error(&e))?;
        (world_params, learner_params)
    };
    let exp = Experiment {
        body,
        world: Choice {
            name: world.name,
            params: world_params,
        },
        learner: Choice {
            name: learner.name,
            params: learner_params,
        },
    };
    check(&src, &exp)?;
    Ok(exp)
}

/// A `[world]` or `[learner]` table split into its name and the rest (the entry's parameters).
struct Named<'i> {
    name: String,
    name_span: Range<usize>,
    rest: ValueDeserializer<'i>,
}

fn take_choice<'i>(
    src: &Source<'_>,
    root: &mut DeTable<'i>,
    section: &str,
    file_span: &Range<usize>,
) -> Result<Named<'i>, ExperimentError> {
    let known = if section == "world" {
        registry::world_names()
    } else {
        registry::learner_names()
    };
    let Some(value) = root.remove(section) else {
        return Err(src.error(
            file_span.start..file_span.start,
            Some(section.into()),
            format!("the experiment has no [{section}] table"),
            &format!("add [{section}] with name = one of {known} and its parameters"),
        ));
    };
    let span = value.span();
    let DeValue::Table(mut table) = value.into_inner() else {
        return Err(src.error(
            span,
            Some(section.into()),
            format!("`{section}` must be a table"),
            "write it as [section]",
        ));
    };
    let Some(name) = table.remove("name") else {
        return Err(src.error(
            span,
            Some(format!("{section}.name")),
            format!("[{section}] has no `name`"),
            &format!("add name = one of {known}"),
        ));
    };
    let name_span = name.span();
    let Some(name_text) = name.get_ref().as_str().map(str::to_string) else {
        return Err(src.error(
            name_span,
            Some(format!("{section}.name")),
            "`name` must be a string",
            &format!("one of {known}"),
        ));
    };
    Ok(Named {
        name: name_text,
        name_span,
        rest: ValueDeserializer::from(Spanned::new(span, DeValue::Table(table))),
    })
}

/// What the schema cannot say: limits that fit the kind, a name fit for a directory, parameters the
/// world and learner accept.
fn check(src: &Source<'_>, exp: &Experiment) -> Result<(), ExperimentError> {
    let b = &exp.body;
    let bad = |table: &str, key: &str, message: String, hint: &str| {
        let qualified = if table.is_empty() {
            key.to_string()
        } else {
            format!("{table}.{key}")
        };
        Err(src.error(src.find(table, key), Some(qualified), message, hint))
    };
    if b.name.is_empty()
        || !b
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
    {
        return bad(
            "",
            "name",
            format!("name {:?} cannot name a run directory", b.name),
            "use letters, digits, - _ .",
        );
    }
    let budget = b.budget;
    if budget.steps.is_none() && budget.episodes.is_none() && budget.minutes.is_none() {
        return bad(
            "budget",
            "episodes",
            "the learning phase has no end".into(),
            "set budget.steps, budget.episodes or budget.minutes",
        );
    }
    for (key, v) in [("steps", budget.steps), ("episodes", budget.episodes)] {
        if v == Some(0) {
            return bad(
                "budget",
                key,
                format!("budget.{key} is 0"),
                "give a positive number or leave it out",
            );
        }
    }
    if let Some(m) = budget.minutes {
        if !(m.is_finite() && m > 0.0) {
            return bad(
                "budget",
                "minutes",
                format!("budget.minutes = {m}"),
                "give a positive number of emulated minutes",
            );
        }
    }
    if b.log.window == 0 || b.log.checkpoint_every == 0 {
        let key = if b.log.window == 0 {
            "window"
        } else {
            "checkpoint_every"
        };
        return bad(
            "log",
            key,
            format!("log.{key} is 0"),
            "give a positive number of episodes",
        );
    }
    if let Some(t) = &b.target {
        if !(t.value.is_finite() && t.tolerance.is_finite() && t.tolerance >= 0.0) {
            return bad(
                "target",
                "value",
                "target.value and target.tolerance must be finite (tolerance >= 0)".into(),
                "fix them",
            );
        }
    }
    match b.kind {
        Kind::Direct => {
            if budget.minutes.is_some() || b.eval.minutes.is_some() {
                let table = if budget.minutes.is_some() {
                    "budget"
                } else {
                    "eval"
                };
                return bad(
                    table,
                    "minutes",
                    "a direct world has no emulated time".into(),
                    "use steps or episodes, or kind = \"on-device\"",
                );
            }
            if budget.steps.is_none() && budget.episodes.is_none() {
                return bad(
                    "budget",
                    "episodes",
                    "a direct run needs budget.steps or budget.episodes".into(),
                    "set one",
                );
            }
            trial_build(src, exp)
        }
        Kind::OnDevice => {
            let device = b.device.as_ref();
            if device.and_then(|d| d.mcu.as_ref()).is_none()
                || device.and_then(|d| d.image.as_ref()).is_none()
            {
                return bad(
                    "device",
                    "mcu",
                    "an on-device experiment needs [device] mcu and image".into(),
                    "add them",
                );
            }
            Ok(())
        }
    }
}

/// Build the world and the learner once, so a parameter out of range is reported at its line.
fn trial_build(src: &Source<'_>, exp: &Experiment) -> Result<(), ExperimentError> {
    let world_entry =
        registry::world(&exp.world.name).ok_or_else(|| unknown("world", &exp.world.name))?;
    let learner_entry = registry::learner(&exp.learner.name)
        .ok_or_else(|| unknown("learner", &exp.learner.name))?;
    let env = world_entry
        .build(&exp.world.params, TRIAL_SEED)
        .map_err(|e| match e {
            ExperimentError::Env(e) => src.error(
                src.find("world", "name"),
                Some("world".into()),
                e.to_string(),
                "fix the world's parameters",
            ),
            other => other,
        })?;
    let mut probe = world_entry.build(&exp.world.params, TRIAL_SEED)?;
    let first = probe.reset();
    let input = super::agent::Input::of(probe.as_ref(), &first);
    match learner_entry.build_agent(&exp.learner.params, input, env.action_count(), TRIAL_SEED) {
        Ok(_) => Ok(()),
        Err(ExperimentError::Learn(LearnError::BadParameter { name, value, why })) => Err(src
            .error(
                src.find("learner", name),
                Some(format!("learner.{name}")),
                format!("{name} = {value} is invalid: {why}"),
                "change the value",
            )),
        Err(e @ ExperimentError::Unsupported { .. }) => Err(src.error(
            src.find("world", "name"),
            Some("world.name".into()),
            e.to_string(),
            "a tabular learner needs a discrete world (or a task that discretises it); ddqn takes sensor readings",
        )),
        Err(e) => Err(e),
    }
}

fn unknown(what: &'static str, name: &str) -> ExperimentError {
    ExperimentError::BadParams {
        what,
        name: name.into(),
        message: "no such entry in the registry".into(),
    }
}
