//! `penumbra bench`: throughput measurements (medians of several runs), and
//! how meshing scales with the size of generated scenes ([`scale`]).

mod interpolate;
mod process;
mod scale;

pub use interpolate::interpolate;
pub use scale::scale;

use std::time::Instant;

use crate::output;
use anyhow::{bail, Result};
use penumbra::backprojection::{from_point, FaceClass, Query};
use penumbra::irradiance;
use penumbra::scene::{Scene, SurfaceSampler};
use rand::SeedableRng;
use rayon::prelude::*;

use crate::args::{BenchIrradianceArgs, BenchMeshArgs};
use crate::scene_arg;

/// Up to `count` random penumbra points (area-uniform over all polygons).
fn penumbra_points(scene: &Scene, count: usize) -> Result<Vec<Query>> {
    let sampler = SurfaceSampler::new(scene)?;
    let chunks = rayon::current_num_threads().max(1) * 4;
    let per_chunk = count.div_ceil(chunks);
    Ok((0..chunks)
        .into_par_iter()
        .flat_map_iter(|c| {
            let mut rng = rand_pcg::Pcg64::seed_from_u64(0x5eed + c as u64);
            let mut found = Vec::with_capacity(per_chunk);
            for _ in 0..per_chunk * 400 {
                if found.len() == per_chunk {
                    break;
                }
                let (id, p) = sampler.sample(&mut rng);
                let q = Query::on_polygon(scene, id, p);
                if from_point(scene, &q).class == FaceClass::Penumbra {
                    found.push(q);
                }
            }
            found
        })
        .take_any(count)
        .collect())
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(|a, b| a.total_cmp(b));
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

/// Run `penumbra bench irradiance`.
pub fn irradiance(args: &BenchIrradianceArgs) -> Result<()> {
    if args.points == 0 || args.runs == 0 {
        bail!("--points and --runs must be positive");
    }
    let scene = scene_arg::load(&args.scene)?;
    crate::meshing::single_light(&scene, "bench irradiance")?;
    let points = penumbra_points(&scene, args.points)?;
    if points.is_empty() {
        bail!(
            "{}: no penumbra point found on any polygon (is anything casting a shadow?)",
            scene.name()
        );
    }
    let mut times = Vec::with_capacity(args.runs);
    let mut checksum = 0.0;
    for _ in 0..args.runs {
        let start = Instant::now();
        checksum = if args.gradient {
            points
                .par_iter()
                .map(|q| irradiance::at_point(&scene, q).irradiance)
                .sum::<f64>()
        } else {
            points
                .par_iter()
                .map(|q| irradiance::value_at_point(&scene, q))
                .sum::<f64>()
        };
        times.push(start.elapsed().as_secs_f64());
    }
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    let max = times.iter().copied().fold(0.0, f64::max);
    let med = median(times);
    let rate = points.len() as f64 / med;
    let threads = rayon::current_num_threads();
    if args.json {
        let v = serde_json::json!({
            "scene": scene.name(), "points": points.len(), "runs": args.runs, "threads": threads,
            "gradient": args.gradient, "median_s": med, "min_s": min, "max_s": max,
            "points_per_s": rate, "mean_irradiance": checksum / points.len() as f64,
        });
        output::print(&serde_json::to_string_pretty(&v)?)?;
    } else {
        output::print(&format!(
            "{}: {} penumbra points, {} runs on {threads} threads: median {:.4} s (min {:.4}, max {:.4}) = {:.0} points/s{}",
            scene.name(),
            points.len(),
            args.runs,
            med,
            min,
            max,
            rate,
            if args.gradient { " (with gradient)" } else { "" }
        ))?;
    }
    Ok(())
}

/// Run `penumbra bench mesh`: the medians of the meshing times (every
/// light's mesh, for a scene with several), the CPU
/// time of the meshing over its wall time and the process's peak memory
/// (`/proc`; `null` in JSON where it is unavailable), the number of
/// receivers whose meshing failed (listed on standard error), and the
/// mesh-based irradiance throughput.
pub fn mesh(args: &BenchMeshArgs) -> Result<()> {
    if args.runs == 0 || args.points == 0 {
        bail!("--runs and --points must be positive");
    }
    let scene = scene_arg::load(&args.scene)?;
    let (mut walls, mut t_m, mut t_bp) = (Vec::new(), Vec::new(), Vec::new());
    let mut cpu = Vec::new();
    let mut mesh = None;
    for _ in 0..args.runs {
        // Free the previous run's mesh first: the peak memory is one mesh's.
        drop(mesh.take());
        let (start, cpu_start) = (Instant::now(), process::cpu_seconds());
        let m = Built::new(&scene);
        walls.push(start.elapsed().as_secs_f64());
        cpu.push(process::cpu_seconds().zip(cpu_start).map(|(b, a)| b - a));
        // Per-receiver times are summed over threads: scale them to the wall clock.
        let (mesh_s, bp_s) = m.timings();
        let busy = mesh_s + bp_s;
        let wall = *walls.last().expect("pushed");
        t_m.push(mesh_s / busy * wall);
        t_bp.push(bp_s / busy * wall);
        mesh = Some(m);
    }
    let mesh = mesh.expect("at least one run");
    let faces = mesh.faces();
    let points = penumbra_points(&scene, args.points)?;
    let mut rates = Vec::new();
    for _ in 0..args.runs {
        let start = Instant::now();
        let sum: f64 = points
            .par_iter()
            .map(|q| mesh.irradiance_value(&scene, q))
            .sum();
        std::hint::black_box(sum);
        rates.push(points.len() as f64 / start.elapsed().as_secs_f64());
    }
    // CPU over wall time of all the meshing runs together (the CPU clock
    // counts in steps of 10 ms, so the longer the total the finer the ratio).
    let cpu: Option<Vec<f64>> = cpu.into_iter().collect();
    let cpu_over_wall = cpu
        .as_ref()
        .map(|c| c.iter().sum::<f64>() / walls.iter().sum::<f64>().max(f64::MIN_POSITIVE));
    let cpu_s = cpu.map(median);
    let (wall, t_m, t_bp, rate) = (median(walls), median(t_m), median(t_bp), median(rates));
    // The high-water mark of the whole run: scene, mesh, penumbra points.
    let peak = process::peak_memory_bytes();
    if args.json {
        let v = serde_json::json!({
            "scene": scene.name(), "runs": args.runs, "threads": rayon::current_num_threads(),
            "polygons": scene.polygons().len(),
            "t_total_s": wall, "t_m_s": t_m, "t_bp_s": t_bp, "faces": faces,
            "cpu_s": cpu_s, "cpu_over_wall": cpu_over_wall, "peak_memory_bytes": peak,
            "lights": scene.lights().len(),
            "meshing_failures": mesh.failures(),
            "mesh_points_per_s": rate, "points": points.len(),
        });
        output::print(&serde_json::to_string_pretty(&v)?)?;
    } else {
        let cpu = cpu_over_wall.map_or(String::new(), |r| format!("; cpu/wall {r:.2}"));
        let mib = peak.map_or(String::new(), |b| format!("; peak memory {}", mebibytes(b)));
        let lights = match scene.lights().len() {
            1 => String::new(),
            n => format!(" under {n} lights"),
        };
        output::print(&format!(
            "{}: {faces} faces{lights}; mesh + backprojections median {wall:.3} s (t_m {t_m:.3} s, t_bp {t_bp:.3} s) over {} runs{cpu}; mesh irradiance {rate:.0} points/s{mib}",
            scene.name(),
            args.runs
        ))?;
    }
    Ok(())
}

/// The mesh a benchmark run builds: one light's, or every light's (each
/// meshed on its own, [`penumbra::mesh::mesh_lights`]).
enum Built {
    One(penumbra::mesh::SceneMesh),
    Several(penumbra::mesh::LightsMesh),
}

impl Built {
    fn new(scene: &Scene) -> Built {
        if scene.lights().len() > 1 {
            Built::Several(crate::meshing::build_lights(scene))
        } else {
            Built::One(crate::meshing::build(scene))
        }
    }

    /// Seconds of arrangements and of backprojections, summed over threads.
    fn timings(&self) -> (f64, f64) {
        match self {
            Built::One(m) => (m.t_mesh, m.t_backprojection),
            Built::Several(m) => m.timings(),
        }
    }

    /// Faces of every light's mesh (the sides facing each light).
    fn faces(&self) -> usize {
        let count = |m: &penumbra::mesh::SceneMesh| -> usize {
            m.receivers.iter().map(|r| r.faces.len()).sum()
        };
        match self {
            Built::One(m) => count(m),
            Built::Several(m) => m.lights.iter().map(count).sum(),
        }
    }

    fn failures(&self) -> usize {
        match self {
            Built::One(m) => m.failures.len(),
            Built::Several(m) => m.failures().count(),
        }
    }

    fn irradiance_value(&self, scene: &Scene, q: &Query) -> f64 {
        match self {
            Built::One(m) => m.irradiance_value(scene, q),
            Built::Several(m) => m.irradiance_value(scene, q),
        }
    }
}

/// A byte count in MiB, one decimal.
fn mebibytes(bytes: u64) -> String {
    format!("{:.1} MiB", bytes as f64 / (1024.0 * 1024.0))
}
