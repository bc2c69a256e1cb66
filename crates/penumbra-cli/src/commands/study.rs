//! `penumbra study`: monotonicity statistics, laid out like the paper's Tables I and II.

use anyhow::Result;
use penumbra::scene::Scene;
use penumbra::study::paper::{tables, TableRow};
use penumbra::study::{self, Study};

use crate::args::StudyArgs;
use crate::suite::{self, Runs};
use crate::{meshing, output};

fn study_of(scene: &Scene) -> Result<Study> {
    let m = meshing::build(scene);
    meshing::check(scene, &m)?;
    Ok(study::study_scene(scene, &m))
}

/// The files `study` writes into its output directory.
const FILES: [&str; 4] = ["table1.md", "table1.csv", "table2.md", "table2.csv"];

pub fn run(args: &StudyArgs) -> Result<()> {
    args.runs.check()?;
    // The tables are written into a temporary directory, moved into place at the end.
    let out = output::AtomicDir::create(&args.output, &|rel| {
        FILES.iter().any(|f| rel == std::path::Path::new(f))
    })?;
    let rows: Vec<TableRow> = match args.runs.runs("study")? {
        Runs::Paper(groups) => {
            let studies = suite::each_run(&groups, "study", study_of)?;
            (groups.iter().zip(studies))
                .map(|(g, studies)| {
                    let paper = (g.paper_edges, g.paper_diagonals);
                    let mean = Study::mean(&studies);
                    (g.label.to_string(), studies.len(), mean, Some(paper))
                })
                .collect()
        }
        Runs::One(scene) => vec![(scene.name().to_string(), 1, study_of(&scene)?, None)],
    };
    let [t1, c1, t2, c2] = tables(&rows);
    for (file, text) in FILES.iter().zip([&t1, &c1, &t2, &c2]) {
        out.write(file, text.as_bytes())?;
    }
    out.commit()?;
    output::print(&format!("{t1}\n{t2}"))?;
    Ok(())
}
