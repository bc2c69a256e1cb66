//! `penumbra study`: monotonicity statistics, laid out like the paper's Tables I and II.

use anyhow::{bail, Result};
use penumbra::scene::Scene;
use penumbra::study::paper::{suite, tables};
use penumbra::study::{self, Study};

use crate::args::{SceneArgs, StudyArgs};
use crate::{meshing, output, progress, scene_arg};

fn study_of(scene: &Scene) -> Result<Study> {
    let m = meshing::build(scene);
    meshing::check(scene, &m)?;
    Ok(study::study_scene(scene, &m))
}

/// The files `study` writes into its output directory.
const FILES: [&str; 4] = ["table1.md", "table1.csv", "table2.md", "table2.csv"];

pub fn run(args: &StudyArgs) -> Result<()> {
    if args.suite.is_some() && (args.light.is_some() || args.radiance.is_some()) {
        bail!("--light and --radiance apply with --scene, not with --suite paper (which uses the paper's light positions)");
    }
    // The tables are written into a temporary directory, moved into place at the end.
    let out = output::AtomicDir::create(&args.output, &|rel| {
        FILES.iter().any(|f| rel == std::path::Path::new(f))
    })?;
    let mut rows = Vec::new();
    match (&args.suite, &args.scene) {
        (Some(_), _) => {
            let groups = suite();
            let bar = progress::bar(groups.iter().map(|g| g.runs.len() as u64).sum(), "study");
            for g in groups {
                let mut studies = Vec::new();
                for (name, k) in &g.runs {
                    let scene = penumbra::scene::builtin::load(name, *k)?;
                    studies.push(study_of(&scene)?);
                    bar.inc(1);
                }
                rows.push((
                    g.label.to_string(),
                    g.runs.len(),
                    Study::mean(&studies),
                    Some((g.paper_edges, g.paper_diagonals)),
                ));
            }
            bar.finish_and_clear();
        }
        (None, Some(name)) => {
            let scene = scene_arg::load(&SceneArgs {
                scene: name.clone(),
                light: args.light.clone().into_iter().collect(),
                radiance: args.radiance.into_iter().collect(),
                strict: false,
            })?;
            crate::meshing::single_light(&scene, "study")?;
            rows.push((scene.name().to_string(), 1, study_of(&scene)?, None));
        }
        (None, None) => bail!("give --suite paper or --scene NAME"),
    }
    let [t1, c1, t2, c2] = tables(&rows);
    for (file, text) in FILES.iter().zip([&t1, &c1, &t2, &c2]) {
        out.write(file, text.as_bytes())?;
    }
    out.commit()?;
    output::print(&format!("{t1}\n{t2}"))?;
    Ok(())
}
