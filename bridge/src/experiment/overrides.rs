//! Changing keys of a resolved experiment from the command line (`--set learner.alpha=0.5`) and for the
//! cells of a sweep: the change is made to the resolved TOML and the result is checked as a file is.
//!
//! A key is a dotted path (`learner.alpha`, `world.slippery`, `budget.episodes`, `seed`), or a bare name
//! looked up in `[learner]`, then `[world]`, at any depth (`alpha`, `temperature`), which must be unique.
//! A number given for a schedule (`temperature = { kind = "exponential", .. }`) makes it constant.

use super::config::Experiment;
use super::error::ExperimentError;
use super::load::load_str;

/// Sections searched, in order, for a bare key.
const BARE_KEY_SECTIONS: [&str; 2] = ["learner", "world"];

/// One change: a key and its new value.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// The key as given.
    pub key: String,
    /// The value.
    pub value: toml::Value,
}

impl std::fmt::Display for Assignment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.key, self.value)
    }
}

/// A value as written on a command line: TOML (`0.5`, `true`, `"x"`, `[1, 2]`), else a bare string.
pub fn parse_value(text: &str) -> toml::Value {
    let text = text.trim();
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

/// `KEY=VALUE`.
pub fn parse_assignment(arg: &str) -> Result<Assignment, ExperimentError> {
    let (key, value) = arg
        .split_once('=')
        .ok_or_else(|| ExperimentError::BadOverride {
            arg: arg.into(),
            reason: "expected KEY=VALUE, for example learner.alpha=0.5".into(),
        })?;
    check_key(arg, key.trim())?;
    Ok(Assignment {
        key: key.trim().into(),
        value: parse_value(value),
    })
}

/// `KEY=V1,V2,...` (a sweep axis). Values are split at commas outside brackets and quotes.
pub fn parse_axis(arg: &str) -> Result<(String, Vec<toml::Value>), ExperimentError> {
    let (key, values) = arg
        .split_once('=')
        .ok_or_else(|| ExperimentError::BadOverride {
            arg: arg.into(),
            reason: "expected KEY=V1,V2,..., for example alpha=0.01,0.1,0.5".into(),
        })?;
    check_key(arg, key.trim())?;
    let (mut out, mut depth, mut quoted, mut start) = (Vec::new(), 0i32, false, 0);
    for (i, c) in values.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                out.push(parse_value(&values[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(parse_value(&values[start..]));
    if values.trim().is_empty() {
        return Err(ExperimentError::BadOverride {
            arg: arg.into(),
            reason: "no values".into(),
        });
    }
    Ok((key.trim().into(), out))
}

fn check_key(arg: &str, key: &str) -> Result<(), ExperimentError> {
    if key.is_empty() || key.split('.').any(|p| p.is_empty()) {
        return Err(ExperimentError::BadOverride {
            arg: arg.into(),
            reason: "the key is empty".into(),
        });
    }
    Ok(())
}

/// The experiment with `changes` made, checked again; `origin` names the result in messages.
pub fn apply(
    exp: &Experiment,
    changes: &[Assignment],
    origin: &str,
) -> Result<Experiment, ExperimentError> {
    if changes.is_empty() {
        return Ok(exp.clone());
    }
    let mut table = exp.to_table()?;
    for change in changes {
        let path =
            resolve_key(&table, &change.key).map_err(|reason| ExperimentError::BadOverride {
                arg: change.to_string(),
                reason,
            })?;
        set(&mut table, &path, change.value.clone()).map_err(|reason| {
            ExperimentError::BadOverride {
                arg: change.to_string(),
                reason,
            }
        })?;
    }
    let text = toml::to_string(&table).map_err(|e| ExperimentError::BadOverride {
        arg: changes
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(" "),
        reason: e.to_string(),
    })?;
    let list = changes
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ");
    load_str(&text, &format!("{origin} with {list}"))
}

/// The keys and tables at the top of an experiment: a dotted key that starts with one is a full path.
const TOP_LEVEL: [&str; 12] = [
    "name",
    "description",
    "seed",
    "kind",
    "world",
    "learner",
    "budget",
    "eval",
    "target",
    "log",
    "device",
    "sweep",
];

/// The dotted path a key stands for in `table`: a full path (`learner.alpha`, `budget.steps`), or the
/// end of a unique path in `[learner]`, then `[world]` (`alpha`, `temperature.rate`).
pub fn resolve_key(table: &toml::Table, key: &str) -> Result<Vec<String>, String> {
    let parts: Vec<String> = key.split('.').map(str::to_string).collect();
    if TOP_LEVEL.contains(&parts[0].as_str()) {
        return Ok(parts);
    }
    for section in BARE_KEY_SECTIONS {
        let mut found = Vec::new();
        if let Some(toml::Value::Table(t)) = table.get(section) {
            find(t, &parts, &mut vec![section.to_string()], &mut found);
        }
        match found.len() {
            0 => continue,
            1 => return Ok(found.remove(0)),
            _ => {
                let all: Vec<String> = found.iter().map(|p| p.join(".")).collect();
                return Err(format!(
                    "`{key}` is ambiguous: it is {}; give the full key",
                    all.join(" and ")
                ));
            }
        }
    }
    Err(format!(
        "no key `{key}` in [learner] or [world]: give the full key, such as learner.{key}"
    ))
}

/// Every path under `table` whose last segments are `tail`.
fn find(table: &toml::Table, tail: &[String], at: &mut Vec<String>, found: &mut Vec<Vec<String>>) {
    for (k, v) in table {
        at.push(k.clone());
        if at.ends_with(tail) {
            found.push(at.clone());
        } else if let toml::Value::Table(t) = v {
            find(t, tail, at, found);
        }
        at.pop();
    }
}

fn set(table: &mut toml::Table, path: &[String], value: toml::Value) -> Result<(), String> {
    let (last, parents) = path.split_last().ok_or("empty key")?;
    let mut here = table;
    for p in parents {
        here = match here
            .entry(p.clone())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        {
            toml::Value::Table(t) => t,
            _ => return Err(format!("`{p}` is a value, not a table")),
        };
    }
    let is_schedule =
        matches!(here.get(last), Some(toml::Value::Table(t)) if t.contains_key("kind"));
    let value = match value {
        toml::Value::Float(_) | toml::Value::Integer(_) if is_schedule => {
            let v = value
                .as_float()
                .or(value.as_integer().map(|i| i as f64))
                .unwrap_or_default();
            let mut t = toml::Table::new();
            t.insert("kind".into(), "constant".into());
            t.insert("value".into(), toml::Value::Float(v));
            toml::Value::Table(t)
        }
        other => other,
    };
    here.insert(last.clone(), value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::defaults::lake_experiment as default_experiment;

    #[test]
    fn bare_and_dotted_keys_change_the_experiment() {
        let exp = default_experiment().unwrap();
        let changes = [
            parse_assignment("alpha=0.5").unwrap(),
            parse_assignment("temperature=0.2").unwrap(),
            parse_assignment("world.slippery=false").unwrap(),
            parse_assignment("seed=9").unwrap(),
            parse_assignment("budget.steps=100").unwrap(),
        ];
        let changed = apply(&exp, &changes, "default").unwrap();
        assert_eq!(changed.learner.params["alpha"].as_float(), Some(0.5));
        let t = &changed.learner.params["exploration"]["temperature"];
        assert_eq!(
            (t["kind"].as_str(), t["value"].as_float()),
            (Some("constant"), Some(0.2))
        );
        assert_eq!(changed.world.params["slippery"].as_bool(), Some(false));
        assert_eq!(changed.body.seed, 9);
        assert_eq!(changed.body.budget.steps, Some(100));
        let rate = apply(
            &exp,
            &[parse_assignment("temperature.rate=0.999").unwrap()],
            "d",
        )
        .unwrap();
        assert_eq!(
            rate.learner.params["exploration"]["temperature"]["rate"].as_float(),
            Some(0.999)
        );
    }

    #[test]
    fn bad_changes_are_errors_that_name_them() {
        let exp = default_experiment().unwrap();
        assert!(matches!(
            parse_assignment("alpha"),
            Err(ExperimentError::BadOverride { .. })
        ));
        let bad = apply(&exp, &[parse_assignment("beta=1").unwrap()], "d").unwrap_err();
        assert!(bad.to_string().contains("beta"), "{bad}");
        let bad = apply(&exp, &[parse_assignment("alpha=7").unwrap()], "d").unwrap_err();
        assert!(bad.to_string().contains("learner.alpha"), "{bad}");
        let (key, values) = parse_axis("alpha=0.01,0.1,[1, 2],\"a,b\"").unwrap();
        assert_eq!(key, "alpha");
        assert_eq!(values.len(), 4);
        assert_eq!(values[3].as_str(), Some("a,b"));
    }
}
