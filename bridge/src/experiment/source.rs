//! An experiment file's text, to turn byte offsets into lines and keys for error messages.

use super::error::{ExperimentError, Location};
use std::ops::Range;

/// What every message about an experiment file ends with: where the complete schema is.
pub const SCHEMA_HINT: &str = "`tether train --plan` prints the default experiment with every key";

/// The text of an experiment file and the name to report it under.
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    /// The whole file.
    pub text: &'a str,
    /// Its name in messages (a path, or `<embedded default>`).
    pub origin: &'a str,
}

impl<'a> Source<'a> {
    /// The line and column of byte `offset`.
    pub fn location(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let before = &self.text.as_bytes()[..offset];
        let line = before.iter().filter(|b| **b == b'\n').count() + 1;
        let line_start = before
            .iter()
            .rposition(|b| *b == b'\n')
            .map_or(0, |p| p + 1);
        let column = self
            .text
            .get(line_start..offset)
            .map_or(1, |s| s.chars().count() + 1);
        Location {
            file: self.origin.to_string(),
            line,
            column,
        }
    }

    /// An error at `span` with `key` to blame.
    pub fn error(
        &self,
        span: Range<usize>,
        key: Option<String>,
        message: impl Into<String>,
        hint: &str,
    ) -> ExperimentError {
        ExperimentError::Invalid {
            at: self.location(span.start),
            key,
            message: message.into(),
            hint: format!("{hint}; {SCHEMA_HINT}."),
        }
    }

    /// A TOML or schema error from the `toml` crate, with the key it is about and what to do.
    pub fn toml_error(&self, e: &toml::de::Error) -> ExperimentError {
        let mut span = e.span().unwrap_or(0..0);
        let message = e.message().trim_end_matches('\n').to_string();
        let named = backticked(&message);
        // A field of an inline table (`temperature = { kind = .. }`) or of an internally tagged enum is
        // reported at the whole table's value: the field belongs under the key written on that line.
        let field = |at: usize, k: &str| match self.key_at(at) {
            Some(outer) if outer.rsplit('.').next() != Some(k) => format!("{outer}.{k}"),
            Some(outer) => outer,
            None => self.qualify(at, k),
        };
        let (key, hint) = if message.starts_with("unknown field") {
            let key = named.map(|k| {
                if self.text.get(span.clone()) != Some(k) {
                    if let Some(at) = self.assignment_within(&self.extent(&span), k) {
                        span = at..at + k.len();
                    }
                }
                field(span.start, k)
            });
            (key, "remove the key or fix its spelling")
        } else if message.starts_with("missing field") {
            (named.map(|k| field(span.start, k)), "add the key")
        } else if message.starts_with("invalid type") || message.starts_with("invalid value") {
            (
                self.key_at(span.start),
                "give the key a value of the type expected",
            )
        } else if message.starts_with("unknown variant") {
            (self.key_at(span.start), "use one of the values listed")
        } else {
            (self.key_at(span.start), "fix the TOML syntax")
        };
        self.error(span, key, message, hint)
    }

    /// A `[header]` span grown to the whole table it opens (up to the next header outside it).
    fn extent(&self, span: &Range<usize>) -> Range<usize> {
        let Some(header) = self.text.get(span.clone()).filter(|h| h.starts_with('[')) else {
            return span.clone();
        };
        let name = header
            .trim_matches(|c| c == '[' || c == ']')
            .trim()
            .to_string();
        let mut end = span.end;
        for line in self.text[span.end..].split_inclusive('\n') {
            let t = line.trim();
            if t.starts_with('[') {
                let inner = t.trim_matches(|c| c == '[' || c == ']').trim();
                if !inner.starts_with(&format!("{name}.")) {
                    break;
                }
            }
            end += line.len();
        }
        span.start..end
    }

    /// The offset of `key = ...` inside `span` (a key an error names without pointing at it).
    fn assignment_within(&self, span: &Range<usize>, key: &str) -> Option<usize> {
        let inside = self.text.get(span.clone())?;
        let word = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
        inside
            .match_indices(key)
            .map(|(i, _)| i)
            .find(|&i| {
                let before = inside[..i].chars().next_back();
                let after = inside[i + key.len()..].trim_start();
                !before.is_some_and(word) && after.starts_with('=')
            })
            .map(|i| span.start + i)
    }

    /// The table (`[header]`) in force at `offset`, as a dotted path ("" for the top level).
    pub fn table_at(&self, offset: usize) -> String {
        let head = self.text.get(..offset.min(self.text.len())).unwrap_or("");
        head.lines()
            .rev()
            .map(str::trim)
            .find(|l| l.starts_with('['))
            .map(|l| {
                l.trim_start_matches('[')
                    .split(']')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_string()
            })
            .unwrap_or_default()
    }

    /// `key` as a dotted path from the top of the file, for a key written in the table at `offset`.
    pub fn qualify(&self, offset: usize, key: &str) -> String {
        // An offset on a `[header]` line itself belongs to that header's table.
        let line_end = self.text[offset.min(self.text.len())..]
            .find('\n')
            .map_or(self.text.len(), |p| offset + p);
        let table = self.table_at(line_end);
        if table.is_empty() {
            key.to_string()
        } else {
            format!("{table}.{key}")
        }
    }

    /// The key whose value (or which itself) is at `offset`, read from its line (`key = value`).
    pub fn key_at(&self, offset: usize) -> Option<String> {
        let offset = offset.min(self.text.len());
        let start = self.text[..offset].rfind('\n').map_or(0, |p| p + 1);
        let line = self.text[start..].lines().next().unwrap_or("");
        let (key, _) = line.split_once('=')?;
        let key = key.trim().trim_matches('"');
        (!key.is_empty() && !key.starts_with('[')).then(|| self.qualify(offset, key))
    }

    /// The span of the line that sets `key` in table `table` (or of the table's header, or the first
    /// line), to point at a value that is valid TOML but wrong for the experiment.
    pub fn find(&self, table: &str, key: &str) -> Range<usize> {
        let mut current = String::new();
        let mut header = None;
        let mut offset = 0;
        for line in self.text.split_inclusive('\n') {
            let t = line.trim();
            if t.starts_with('[') {
                current = t
                    .trim_start_matches('[')
                    .split(']')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_string();
                if current == table {
                    header = Some(offset..offset + line.len());
                }
            } else if let Some((k, _)) = t.split_once('=') {
                let k = k.trim().trim_matches('"');
                let full = if current.is_empty() {
                    k.to_string()
                } else {
                    format!("{current}.{k}")
                };
                let wanted = if table.is_empty() {
                    key.to_string()
                } else {
                    format!("{table}.{key}")
                };
                if full == wanted || (full.starts_with(table) && full.ends_with(&format!(".{key}")))
                {
                    return offset..offset + line.len();
                }
            }
            offset += line.len();
        }
        header.unwrap_or(0..0)
    }
}

/// The first `name` in backticks in a message (serde names fields that way).
fn backticked(message: &str) -> Option<&str> {
    let rest = message.split_once('`')?.1;
    Some(rest.split_once('`')?.0)
}

#[cfg(test)]
mod tests {
    use super::Source;

    const TEXT: &str = "name = \"x\"\n\n[learner]\nname = \"q\"\nalpha = \"fast\"\n[learner.exploration]\npolicy = \"b\"\n";

    #[test]
    fn offsets_become_lines_tables_and_keys() {
        let src = Source {
            text: TEXT,
            origin: "f.toml",
        };
        let at = TEXT.find("\"fast\"").unwrap();
        assert_eq!(src.location(at).line, 5);
        assert_eq!(src.location(at).column, 9);
        assert_eq!(src.key_at(at).as_deref(), Some("learner.alpha"));
        assert_eq!(
            src.table_at(TEXT.find("policy").unwrap()),
            "learner.exploration"
        );
        assert_eq!(src.key_at(0).as_deref(), Some("name"));
        let line = src.find("learner", "policy");
        assert!(TEXT[line].starts_with("policy"));
        let header = src.find("learner", "gamma");
        assert_eq!(&TEXT[header], "[learner]\n");
    }
}
