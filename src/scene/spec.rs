//! Scene specs in YAML: scene sets of explicit object lists or sampling rules, and
//! generators that expand into many seeded scenes.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::assets::Split;
use crate::config::{self, ConfigError, ConfigFile, Invalid};

/// How objects are put into the bin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Layout {
    /// Dropped from random poses above the bin, one over the other.
    #[default]
    Pile,
    /// Placed in their upright (native) orientation with random yaw, side by side on the floor.
    Packed,
}

/// Draw objects at random from one split of the library.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleRule {
    /// The split the objects are drawn from.
    pub split: Split,
    /// Inclusive range of the object count.
    pub count: [usize; 2],
}

/// One scene: its objects (listed or sampled), its seed and its layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Unique name of the scene within its set.
    pub name: String,
    /// Seed of every random choice of the scene; the cell's `seeds.scenes` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// How the objects are put into the bin.
    #[serde(default)]
    pub layout: Layout,
    /// These library ids, in this order...
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub objects: Vec<String>,
    /// ...or a seeded sample from a split.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample: Option<SampleRule>,
}

/// Expands into `count` scenes named `<prefix>-<i>` with seeds `seed + i`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorSpec {
    /// Scene names are `<prefix>-<i>`, `i` zero-padded to three digits.
    pub prefix: String,
    /// How many scenes to generate.
    pub count: usize,
    /// Seed of the first scene; scene `i` gets `seed + i`.
    pub seed: u64,
    /// How every generated scene's objects are put into the bin.
    #[serde(default)]
    pub layout: Layout,
    /// How every generated scene draws its objects.
    pub sample: SampleRule,
}

/// A named set of scenes in a YAML file: listed scenes and generators.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSet {
    /// Name of the set, used in reports.
    pub name: String,
    /// What the set is for, free text.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Scenes listed one by one.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scenes: Vec<SceneSpec>,
    /// Generators of seeded scene series.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub generate: Vec<GeneratorSpec>,
}

/// The most objects one scene may hold.
pub const MAX_OBJECTS: usize = 40;

impl ConfigFile for SceneSet {
    fn validate(&self) -> Result<(), Invalid> {
        if self.scenes.is_empty() && self.generate.is_empty() {
            return Err(Invalid::new("scenes", &self.scenes, "the set has no scenes and no generator"));
        }
        for (i, s) in self.scenes.iter().enumerate() {
            match (&s.objects[..], &s.sample) {
                ([], None) | ([_, ..], Some(_)) => {
                    return Err(Invalid::new(format!("scenes[{i}]"), &s.name, "give either `objects` or `sample`"));
                }
                (ids, None) if ids.len() > MAX_OBJECTS => {
                    return Err(Invalid::new(
                        format!("scenes[{i}].objects"),
                        ids,
                        format!("at most {MAX_OBJECTS} ids"),
                    ));
                }
                (_, Some(rule)) => check_count(&format!("scenes[{i}].sample.count"), rule)?,
                _ => {}
            }
        }
        for (i, g) in self.generate.iter().enumerate() {
            if g.count == 0 || g.count > 100_000 {
                return Err(Invalid::new(format!("generate[{i}].count"), g.count, "must be 1..=100000"));
            }
            check_count(&format!("generate[{i}].sample.count"), &g.sample)?;
        }
        let mut names = std::collections::HashSet::new();
        if let Some(dup) = self.expand(0).into_iter().find(|s| !names.insert(s.name.clone())) {
            return Err(Invalid::new("scenes", dup.name, "scene name appears twice"));
        }
        Ok(())
    }
}

fn check_count(field: &str, rule: &SampleRule) -> Result<(), Invalid> {
    let [lo, hi] = rule.count;
    if lo == 0 || lo > hi || hi > MAX_OBJECTS {
        return Err(Invalid::new(
            field,
            rule.count,
            format!("must be [min, max] with 1 <= min <= max <= {MAX_OBJECTS}"),
        ));
    }
    Ok(())
}

impl SceneSet {
    /// Reads and validates a scene set file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        config::load(path)
    }

    /// The scene called `name`, or the first of the set when `name` is `None`.
    pub fn find(&self, name: Option<&str>, default_seed: u64) -> Option<SceneSpec> {
        let mut scenes = self.expand(default_seed).into_iter();
        match name {
            Some(n) => scenes.find(|s| s.name == n),
            None => scenes.next(),
        }
    }

    /// Every scene of the set, generators expanded, seeds filled in (`default_seed` where absent).
    pub fn expand(&self, default_seed: u64) -> Vec<SceneSpec> {
        let mut out: Vec<SceneSpec> = self
            .scenes
            .iter()
            .cloned()
            .map(|s| SceneSpec { seed: Some(s.seed.unwrap_or(default_seed)), ..s })
            .collect();
        for g in &self.generate {
            out.extend((0..g.count).map(|i| SceneSpec {
                name: format!("{}-{:03}", g.prefix, i),
                seed: Some(g.seed + i as u64),
                layout: g.layout,
                objects: Vec::new(),
                sample: Some(g.sample),
            }));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SceneSet, ConfigError> {
        config::parse(text, Path::new("set.yaml"), Path::new("."))
    }

    #[test]
    fn explicit_sampled_and_generated_scenes_expand() {
        let set = parse(
            "name: t\nscenes:\n  - { name: a, seed: 5, objects: [x, y] }\n  - { name: b, layout: packed, sample: { split: novel, count: [3, 5] } }\n\
             generate:\n  - { prefix: g, count: 3, seed: 100, sample: { split: seen, count: [5, 10] } }\n",
        )
        .unwrap();
        let scenes = set.expand(9);
        assert_eq!(scenes.len(), 5);
        assert_eq!(scenes[0].seed, Some(5));
        assert_eq!(scenes[1].seed, Some(9));
        assert_eq!(scenes[1].layout, Layout::Packed);
        assert_eq!(scenes[4].name, "g-002");
        assert_eq!(scenes[4].seed, Some(102));
    }

    #[test]
    fn bad_specs_name_file_field_and_value() {
        let cases = [
            ("name: t\nscenes:\n  - { name: a, sample: { split: novel, count: [5, 3] } }\n", "scenes[0].sample.count"),
            ("name: t\nscenes:\n  - { name: a, objects: [] }\n", "either `objects` or `sample`"),
            ("name: t\nscenes:\n  - { name: a, objects: [x] }\n  - { name: a, objects: [y] }\n", "appears twice"),
            ("name: t\nscenes:\n  - { name: a, sample: { split: famous, count: [1, 2] } }\n", "famous"),
            ("name: t\nscenes:\n  - { name: a, objects: [x], colour: red }\n", "colour"),
            ("name: t\n", "no scenes"),
        ];
        for (text, expected) in cases {
            let message = parse(text).unwrap_err().to_string();
            assert!(message.contains("set.yaml") && message.contains(expected), "{expected}: {message}");
        }
    }
}
