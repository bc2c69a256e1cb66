//! The paper's Tables I and II (Sec. III-B): the scenes and light positions
//! each row averages, the paper's published values, and the tables of our
//! study beside them as Markdown and CSV.
//!
//! ```
//! let suite = penumbra::study::paper::suite();
//! assert_eq!(suite.len(), 5);
//! assert_eq!(suite[0].label, "Simple Desk");
//! assert_eq!(suite[0].runs.len(), 9); // the nine light positions
//! ```

use super::Study;

/// One row of the tables: a label, the runs it averages, the paper's values.
pub struct Group {
    /// The row's label (the paper's scene name).
    pub label: &'static str,
    /// The (built-in scene, light position) runs the row averages.
    pub runs: Vec<(&'static str, usize)>,
    /// Table I: e_p, e_nm, %NM, f_l, f_d, f_conc.
    pub paper_edges: [f64; 6],
    /// Table II: d_p, d_nm, %NM, f_d, f_conc.
    pub paper_diagonals: [f64; 5],
    /// Table III (Sec. VII): eps_os, eps_is.
    pub paper_errors: [f64; 2],
    /// Tables IV and V (mesh reduction at area-tol 0.01 and 0.09): n_f,
    /// n'_f, %Red., eps_os, eps_is.
    pub paper_reduction: [[f64; 5]; 2],
    /// Tables VI and VII (degree selection at linear-tol 0.001 and 0.008):
    /// n_eq, n_el, %Lin., eps_os, eps_is.
    pub paper_degrees: [[f64; 5]; 2],
    /// Table VIII (CPU seconds on the paper's 150 MHz R5000): t_tot, t_m,
    /// t_bp, t_ss, t_r at area-tol 0.01, t_r at 0.09.
    pub paper_timings: [f64; 6],
}

/// The rows of the paper's tables, with its values.
pub fn suite() -> Vec<Group> {
    vec![
        simple_desk(),
        desk_drawers(),
        small_source(),
        long_source(),
        big_scene(),
    ]
}

/// The nine runs of a scene with nine light positions.
fn nine(scene: &'static str) -> Vec<(&'static str, usize)> {
    (0..9).map(|k| (scene, k)).collect()
}

/// Simple Desk: the nine light positions of `simple-desk`.
fn simple_desk() -> Group {
    Group {
        label: "Simple Desk",
        runs: nine("simple-desk"),
        paper_edges: [721.9, 25.1, 3.5, 23.1, 0.9, 1.1],
        paper_diagonals: [665.3, 189.6, 28.5, 74.4, 115.1],
        paper_errors: [0.019, 0.461],
        paper_reduction: [
            [344.9, 244.1, 29.2, 0.016, 0.052],
            [344.9, 159.9, 53.6, 0.021, 0.067],
        ],
        paper_degrees: [
            [1049.7, 396.0, 27.4, 0.002, 0.051],
            [1780.2, 1111.1, 38.4, 0.019, 0.063],
        ],
        paper_timings: [21.40, 15.43, 2.98, 0.79, 0.16, 0.16],
    }
}

/// Desk Drawers: the nine light positions of `desk-drawers`.
fn desk_drawers() -> Group {
    Group {
        label: "Desk Drawers",
        runs: nine("desk-drawers"),
        paper_edges: [2386.1, 157.6, 6.6, 33.7, 42.2, 81.7],
        paper_diagonals: [2181.1, 150.0, 6.9, 43.8, 106.2],
        paper_errors: [0.025, 0.664],
        paper_reduction: [
            [1025.4, 673.0, 34.4, 0.019, 0.076],
            [1025.4, 375.0, 63.4, 0.021, 0.102],
        ],
        paper_degrees: [
            [1909.2, 1526.4, 44.4, 0.004, 0.075],
            [2982.0, 3889.3, 56.6, 0.024, 0.097],
        ],
        paper_timings: [116.56, 73.83, 33.68, 1.20, 1.04, 0.74],
    }
}

/// Small Source: both desks under the small light, at light position 4.
fn small_source() -> Group {
    Group {
        label: "Small Source",
        runs: vec![("simple-desk-small", 4), ("desk-drawers-small", 4)],
        paper_edges: [906.0, 73.5, 8.1, 28.5, 12.5, 32.5],
        paper_diagonals: [704.5, 61.0, 8.7, 13.0, 48.0],
        paper_errors: [0.015, 0.716],
        paper_reduction: [
            [421.5, 260.5, 38.2, 0.018, 0.444],
            [421.5, 187.0, 55.6, 0.028, 0.854],
        ],
        paper_degrees: [
            [863.0, 993.5, 53.5, 0.012, 1.348],
            [1702.5, 2010.5, 54.1, 0.030, 1.348],
        ],
        paper_timings: [23.55, 18.61, 1.88, 0.97, 0.23, 0.17],
    }
}

/// Long Source: both desks under the long light, at light position 4.
fn long_source() -> Group {
    Group {
        label: "Long Source",
        runs: vec![("simple-desk-long", 4), ("desk-drawers-long", 4)],
        paper_edges: [1449.0, 114.5, 7.9, 27.5, 30.5, 56.5],
        paper_diagonals: [1366.5, 219.0, 16.0, 65.0, 154.0],
        paper_errors: [0.024, 1.623],
        paper_reduction: [
            [647.0, 385.0, 40.5, 0.106, 0.808],
            [647.0, 237.0, 63.4, 0.099, 1.129],
        ],
        paper_degrees: [
            [1426.5, 866.0, 37.8, 0.012, 0.813],
            [2327.5, 2257.5, 49.2, 0.121, 1.124],
        ],
        paper_timings: [56.56, 40.46, 10.75, 0.80, 0.49, 0.36],
    }
}

/// Big Scene: `big-scene` at its one light position.
fn big_scene() -> Group {
    Group {
        label: "Big Scene",
        runs: vec![("big-scene", 0)],
        paper_edges: [8661.0, 746.0, 8.6, 78.0, 374.0, 294.0],
        paper_diagonals: [8116.0, 776.0, 9.6, 438.0, 338.0],
        paper_errors: [0.004, 0.851],
        paper_reduction: [
            [3840.0, 2529.0, 34.1, 0.016, 1.260],
            [3840.0, 1689.0, 56.0, 0.022, 3.946],
        ],
        paper_degrees: [
            [4736.0, 6630.0, 58.3, 0.004, 0.865],
            [2443.0, 8923.0, 89.3, 0.021, 0.955],
        ],
        paper_timings: [649.22, 440.60, 175.05, 2.14, 13.33, 9.24],
    }
}

/// Our value, with the paper's in parentheses where it has one.
fn cell(ours: f64, paper: Option<f64>) -> String {
    match paper {
        Some(p) => format!("{ours:.1} ({p:.1})"),
        None => format!("{ours:.1}"),
    }
}

/// The paper's Table I and Table II values for a row.
pub type PaperValues = ([f64; 6], [f64; 5]);

/// A table row: label, number of runs averaged, our study, the paper's values.
pub type TableRow = (String, usize, Study, Option<PaperValues>);

/// Tables I and II of `rows`: `[table1.md, table1.csv, table2.md, table2.csv]`.
pub fn tables(rows: &[TableRow]) -> [String; 4] {
    let mut t1 = String::from("# Table I: mesh edge monotonicity of partially occluded faces\n\n\
        Ours, with the paper's value in parentheses. `e_p`: edges next to a penumbral face; `e_nm`: non-monotonic by the endpoint test; \
        `f_l`, `f_d`, `f_conc`: of those, next to a light face, else to a disconnected, else to a concave backprojection; \
        `zero`: an endpoint derivative is zero; `agree`: share where the endpoint test agrees with 20 derivative samples.\n\n\
        | Scene | runs | e_p | e_nm | %NM | f_l | f_d | f_conc | zero | agree |\n|---|---|---|---|---|---|---|---|---|---|\n");
    let mut t2 = String::from("# Table II: mesh diagonal monotonicity in partially occluded faces\n\n\
        Ours, with the paper's value in parentheses. `d_p`: diagonals of penumbral faces; `d_nm`: non-monotonic; \
        `f_d`, `f_conc`: of those, inside a face with a disconnected, else a concave backprojection.\n\n\
        | Scene | runs | d_p | d_nm | %NM | f_d | f_conc | zero | agree |\n|---|---|---|---|---|---|---|---|---|\n");
    let mut c1 = String::from("scene,runs,e_p,e_nm,pct_nm,f_l,f_d,f_conc,zero,agree,paper_e_p,paper_e_nm,paper_pct_nm,paper_f_l,paper_f_d,paper_f_conc\n");
    let mut c2 = String::from("scene,runs,d_p,d_nm,pct_nm,f_d,f_conc,zero,agree,paper_d_p,paper_d_nm,paper_pct_nm,paper_f_d,paper_f_conc\n");
    for (label, runs, s, paper) in rows {
        let (e, d) = (&s.edges, &s.diagonals);
        let pe = |k: usize| paper.map(|p| p.0[k]);
        let pd = |k: usize| paper.map(|p| p.1[k]);
        t1.push_str(&format!(
            "| {label} | {runs} | {} | {} | {} | {} | {} | {} | {:.1} | {:.2} |\n",
            cell(e.tested, pe(0)),
            cell(e.non_monotonic, pe(1)),
            cell(e.percent_non_monotonic(), pe(2)),
            cell(e.light, pe(3)),
            cell(e.disconnected, pe(4)),
            cell(e.concave, pe(5)),
            e.zero,
            e.agreement()
        ));
        t2.push_str(&format!(
            "| {label} | {runs} | {} | {} | {} | {} | {} | {:.1} | {:.2} |\n",
            cell(d.tested, pd(0)),
            cell(d.non_monotonic, pd(1)),
            cell(d.percent_non_monotonic(), pd(2)),
            cell(d.disconnected, pd(3)),
            cell(d.concave, pd(4)),
            d.zero,
            d.agreement()
        ));
        let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
        c1.push_str(&format!(
            "{label},{runs},{},{},{:.3},{},{},{},{},{:.4},{},{},{},{},{},{}\n",
            e.tested,
            e.non_monotonic,
            e.percent_non_monotonic(),
            e.light,
            e.disconnected,
            e.concave,
            e.zero,
            e.agreement(),
            opt(pe(0)),
            opt(pe(1)),
            opt(pe(2)),
            opt(pe(3)),
            opt(pe(4)),
            opt(pe(5))
        ));
        c2.push_str(&format!(
            "{label},{runs},{},{},{:.3},{},{},{},{:.4},{},{},{},{},{}\n",
            d.tested,
            d.non_monotonic,
            d.percent_non_monotonic(),
            d.disconnected,
            d.concave,
            d.zero,
            d.agreement(),
            opt(pd(0)),
            opt(pd(1)),
            opt(pd(2)),
            opt(pd(3)),
            opt(pd(4))
        ));
    }
    [t1, c1, t2, c2]
}
