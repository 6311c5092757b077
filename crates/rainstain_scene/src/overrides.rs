//! `--set path.to.field=value` overrides and `--sweep path=a,b,c` sweeps.
//!
//! A path is dotted field names, with numeric indices into lists
//! (`objects.0.transform.scale`); fields of an enum's struct variant are reached through the
//! variant (`emitters.0.intensity`, `objects.0.shape.path`) and `Some(..)` is looked through.
//! The value is RON, typed by the field it replaces: `[2, 2, 2]`, `MmPerHour(50)`,
//! `Tait(gamma: 7)`. Where the field holds a string, an unquoted value is taken as the string
//! (`objects.0.shape.path=models/bunny.obj`).

use core::str::FromStr;

use crate::kinds::reading_with;
use crate::parse::{error_message, ron_options};
use crate::tree::Node;
use crate::{Scene, SceneError};

/// One `path=value` override.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Override {
    /// Dotted path (`sph.spacing_m`, `emitters.0.intensity`).
    pub path: String,
    /// RON text of the new value.
    pub value: String,
}

impl Override {
    /// Parses `path=value` (split at the first `=`; spaces around either side are ignored).
    pub fn parse(spec: &str) -> Result<Override, SceneError> {
        let (path, value) = split_spec(spec)?;
        Ok(Override {
            path: path.to_string(),
            value: value.to_string(),
        })
    }

    /// The override written back as `path=value`.
    pub fn spec(&self) -> String {
        format!("{}={}", self.path, self.value)
    }
}

impl FromStr for Override {
    type Err = SceneError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Override::parse(s)
    }
}

/// One `path=a,b,c` sweep: the same field set to each value in turn.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sweep {
    /// Dotted path of the swept field.
    pub path: String,
    /// RON text of each value, in order.
    pub values: Vec<String>,
}

impl Sweep {
    /// Parses `path=a,b,c`. Values are split at commas outside brackets, parentheses, braces and
    /// strings, so `objects.0.transform.scale=[1,1,1],[2,2,2]` has two values.
    pub fn parse(spec: &str) -> Result<Sweep, SceneError> {
        let (path, values) = split_spec(spec)?;
        let values: Vec<String> = split_top_level(values)
            .into_iter()
            .map(|v| v.trim().to_string())
            .collect();
        if let Some(i) = values.iter().position(String::is_empty) {
            return Err(SceneError::Override {
                spec: spec.to_string(),
                message: format!("value {} of the sweep is empty", i + 1),
            });
        }
        Ok(Sweep {
            path: path.to_string(),
            values,
        })
    }

    /// The sweep as one override per value.
    pub fn overrides(&self) -> impl Iterator<Item = Override> + '_ {
        self.values.iter().map(|v| Override {
            path: self.path.clone(),
            value: v.clone(),
        })
    }

    /// One copy of `base` per value, with the value applied.
    pub fn scenes(&self, base: &Scene) -> Result<Vec<Scene>, SceneError> {
        self.overrides()
            .map(|o| {
                let mut scene = base.clone();
                scene.apply(&o)?;
                Ok(scene)
            })
            .collect()
    }
}

impl FromStr for Sweep {
    type Err = SceneError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Sweep::parse(s)
    }
}

fn split_spec(spec: &str) -> Result<(&str, &str), SceneError> {
    let err = |message: &str| SceneError::Override {
        spec: spec.to_string(),
        message: message.to_string(),
    };
    let (path, value) = spec
        .split_once('=')
        .ok_or_else(|| err("expected `path.to.field=value`"))?;
    let (path, value) = (path.trim(), value.trim());
    if path.is_empty() {
        return Err(err("the path before `=` is empty"));
    }
    if value.is_empty() {
        return Err(err("the value after `=` is empty"));
    }
    Ok((path, value))
}

/// Splits at commas that are not inside `()`, `[]`, `{}` or a string literal.
pub(crate) fn split_top_level(text: &str) -> Vec<&str> {
    let mut parts = Vec::new();
    let mut depth = 0i32;
    let mut in_string = false;
    let mut escaped = false;
    let mut start = 0;
    for (i, c) in text.char_indices() {
        if in_string {
            match c {
                _ if escaped => escaped = false,
                '\\' => escaped = true,
                '"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    parts
}

impl Scene {
    /// Applies one `path=value` override (see the [module docs](crate::overrides)). On error
    /// the scene is unchanged.
    ///
    /// ```
    /// let mut scene = rainstain_scene::Scene::default_scene();
    /// scene.apply_override("wall.adhesion_k_w=100").unwrap();
    /// assert_eq!(scene.wall.adhesion_k_w, 100.0);
    /// ```
    pub fn apply_override(&mut self, spec: &str) -> Result<(), SceneError> {
        self.apply(&Override::parse(spec)?)
    }

    /// Applies several `path=value` overrides in order, stopping at the first error.
    pub fn apply_overrides<S: AsRef<str>>(
        &mut self,
        specs: impl IntoIterator<Item = S>,
    ) -> Result<(), SceneError> {
        specs
            .into_iter()
            .try_for_each(|s| self.apply_override(s.as_ref()))
    }

    /// Applies a parsed override. On error the scene is unchanged.
    pub fn apply(&mut self, o: &Override) -> Result<(), SceneError> {
        let err = |message: String| SceneError::Override {
            spec: o.spec(),
            message,
        };
        let mut tree = Node::from_value(self).map_err(|e| err(e.to_string()))?;
        let target = tree.get_mut(&o.path).map_err(err)?;
        let old = target.render();

        let mut value = o.value.clone();
        let is_string_field = matches!(&*target, Node::Leaf(t) if t.starts_with('"'));
        if is_string_field && !value.starts_with('"') {
            value = ron::to_string(&o.value).map_err(|e| err(e.to_string()))?;
        }
        if let Err(e) = ron_options().from_str::<ron::Value>(&value) {
            return Err(err(format!(
                "`{value}` is not a RON value ({}); strings need quotes: \"...\"",
                e.code
            )));
        }

        *target = Node::Leaf(value.clone());
        let text = tree.render();
        let read = reading_with(&self.kinds, || ron_options().from_str::<Scene>(&text));
        let mut scene = read.map_err(|e| {
            err(format!(
                "cannot set `{}` to `{value}`: {} (the current value is `{old}`)",
                o.path,
                error_message(&e.code)
            ))
        })?;
        scene.base_dir = self.base_dir.take();
        scene.kinds = self.kinds.clone();
        *self = scene;
        Ok(())
    }
}
