//! The scenes `study` and `evaluate` run on: the paper's suite (every row
//! of its tables: the built-in scenes at the paper's light positions,
//! Secs. III-B and VII) or one scene given with `--scene`.

use anyhow::{bail, Result};
use penumbra::scene::Scene;
use penumbra::study::paper::{suite, Group};

use crate::args::{SceneArgs, SuiteArgs};
use crate::{meshing, progress, scene_arg};

/// What a suite command runs on.
pub enum Runs {
    /// The paper's rows (`--suite paper`).
    Paper(Vec<Group>),
    /// One scene with one light (`--scene`).
    One(Scene),
}

impl SuiteArgs {
    /// Refuse `--light` and `--radiance` with `--suite paper`, whose rows
    /// fix their light positions.
    pub fn check(&self) -> Result<()> {
        if self.suite.is_some() && (self.light.is_some() || self.radiance.is_some()) {
            bail!("--light and --radiance apply with --scene, not with --suite paper (which uses the paper's light positions)");
        }
        Ok(())
    }

    /// The paper's rows, or the scene of `--scene` (refused if it has
    /// several lights: `command` works with one).
    pub fn runs(&self, command: &str) -> Result<Runs> {
        match (&self.suite, &self.scene) {
            (Some(_), _) => Ok(Runs::Paper(suite())),
            (None, Some(name)) => {
                let scene = scene_arg::load(&SceneArgs {
                    scene: name.clone(),
                    light: self.light.clone().into_iter().collect(),
                    radiance: self.radiance.into_iter().collect(),
                    strict: false,
                })?;
                meshing::single_light(&scene, command)?;
                Ok(Runs::One(scene))
            }
            (None, None) => bail!("give --suite paper or --scene NAME"),
        }
    }
}

/// `f` of every run of every row of `groups`, grouped by row, with a
/// progress bar named `command`.
pub fn each_run<T>(
    groups: &[Group],
    command: &str,
    mut f: impl FnMut(&Scene) -> Result<T>,
) -> Result<Vec<Vec<T>>> {
    let bar = progress::bar(groups.iter().map(|g| g.runs.len() as u64).sum(), command);
    let mut rows = Vec::with_capacity(groups.len());
    for g in groups {
        let mut results = Vec::with_capacity(g.runs.len());
        for (name, k) in &g.runs {
            let scene = penumbra::scene::builtin::load(name, *k)?;
            results.push(f(&scene)?);
            bar.inc(1);
        }
        rows.push(results);
    }
    bar.finish_and_clear();
    Ok(rows)
}
