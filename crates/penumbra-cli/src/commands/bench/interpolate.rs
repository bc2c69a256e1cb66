//! `penumbra bench interpolate`: the interpolant's whole pipeline, stage by
//! stage (Table VIII's `t_m`, `t_bp`, `t_ss`, `t_tri`, `t_int`), and how fast the
//! interpolant is evaluated at receiver points.

use std::time::Instant;

use anyhow::{bail, Result};
use glam::DVec2;
use penumbra::interpolation::Interpolant;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

use super::median;
use crate::args::BenchInterpolateArgs;
use crate::{interpolating, meshing, output, scene_arg};

/// Run `penumbra bench interpolate`.
pub fn interpolate(args: &BenchInterpolateArgs) -> Result<()> {
    if args.runs == 0 || args.points == 0 {
        bail!("--runs and --points must be positive");
    }
    let options = interpolating::options(&args.interpolant)?;
    let scene = scene_arg::load(&args.scene)?;
    crate::meshing::single_light(&scene, "bench interpolate")?;
    let mut runs: Vec<[f64; 6]> = Vec::new();
    let mut last = None;
    for _ in 0..args.runs {
        drop(last.take());
        let start = Instant::now();
        let m = meshing::build(&scene);
        let t_mesh = start.elapsed().as_secs_f64();
        let (m, _) = interpolating::reduce(m, &args.interpolant);
        let options = interpolating::for_scene(&options, &args.interpolant, &scene);
        let (i, t) = interpolating::build(&scene, &m, &options);
        let t_tot = start.elapsed().as_secs_f64();
        // Per-receiver mesh times are summed over threads: scale them to the wall clock.
        let busy = (m.t_mesh + m.t_backprojection).max(f64::MIN_POSITIVE);
        runs.push([
            m.t_mesh / busy * t_mesh,
            m.t_backprojection / busy * t_mesh,
            t.structured_sampling,
            t.triangulation,
            t.interpolants,
            t_tot,
        ]);
        last = Some((m, i));
    }
    let (m, i) = last.expect("at least one run");
    let stage = |k: usize| median(runs.iter().map(|r| r[k]).collect());
    let points = receiver_points(&i, args.points);
    let mut rates = Vec::new();
    for _ in 0..args.runs {
        let start = Instant::now();
        let sum: f64 = points
            .par_iter()
            .map(|&(r, p)| i.receivers[r].value(p).unwrap_or(0.0))
            .sum();
        std::hint::black_box(sum);
        rates.push(points.len() as f64 / start.elapsed().as_secs_f64());
    }
    let rate = median(rates);
    let elements: usize = i.receivers.iter().map(|r| r.elements.len()).sum();
    let nodes: usize = penumbra::export::interpolant::interpolant_stats(&scene, &m, &i).nodes;
    let [t_m, t_bp, t_ss, t_tri, t_int, t_tot] = [0, 1, 2, 3, 4, 5].map(stage);
    if args.json {
        let v = serde_json::json!({
            "scene": scene.name(), "runs": args.runs, "threads": rayon::current_num_threads(),
            "t_m_s": t_m, "t_bp_s": t_bp, "t_ss_s": t_ss, "t_tri_s": t_tri, "t_int_s": t_int, "t_tot_s": t_tot,
            "elements": elements, "nodes": nodes, "interp_points_per_s": rate, "points": points.len(),
        });
        output::print(&serde_json::to_string_pretty(&v)?)?;
    } else {
        output::print(&format!(
            "{}: {elements} elements, {nodes} nodes; median over {} runs: total {t_tot:.3} s (t_m {t_m:.3}, t_bp {t_bp:.3}, t_ss {t_ss:.3}, t_tri {t_tri:.3}, t_int {t_int:.3}); evaluation {rate:.0} points/s",
            scene.name(),
            args.runs
        ))?;
    }
    meshing::check(&scene, &m)
}

/// `count` points uniform over the area of all receivers (each in an
/// element drawn by area), with their receiver.
fn receiver_points(i: &Interpolant, count: usize) -> Vec<(usize, DVec2)> {
    let triangles: Vec<(usize, [DVec2; 3])> = i
        .receivers
        .iter()
        .enumerate()
        .flat_map(|(r, ri)| (0..ri.elements.len()).map(move |e| (r, ri.corners(e))))
        .collect();
    let mut cumulative = Vec::with_capacity(triangles.len());
    let mut total = 0.0;
    for (_, [a, b, c]) in &triangles {
        total += 0.5 * (*b - *a).perp_dot(*c - *a).abs();
        cumulative.push(total);
    }
    if triangles.is_empty() {
        return Vec::new();
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(0x1e7);
    (0..count)
        .map(|_| {
            let pick = rng.random::<f64>() * total;
            let k = cumulative
                .partition_point(|&c| c < pick)
                .min(triangles.len() - 1);
            let (r, [a, b, c]) = triangles[k];
            let (mut s, mut t) = (rng.random::<f64>(), rng.random::<f64>());
            if s + t > 1.0 {
                (s, t) = (1.0 - s, 1.0 - t);
            }
            (r, a + (b - a) * s + (c - a) * t)
        })
        .collect()
}
