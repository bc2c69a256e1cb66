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
}

/// The rows of the paper's tables, with its values.
pub fn suite() -> Vec<Group> {
    let nine = |s: &'static str| (0..9).map(|k| (s, k)).collect::<Vec<_>>();
    vec![
        Group {
            label: "Simple Desk",
            runs: nine("simple-desk"),
            paper_edges: [721.9, 25.1, 3.5, 23.1, 0.9, 1.1],
            paper_diagonals: [665.3, 189.6, 28.5, 74.4, 115.1],
            paper_errors: [0.019, 0.461],
        },
        Group {
            label: "Desk Drawers",
            runs: nine("desk-drawers"),
            paper_edges: [2386.1, 157.6, 6.6, 33.7, 42.2, 81.7],
            paper_diagonals: [2181.1, 150.0, 6.9, 43.8, 106.2],
            paper_errors: [0.025, 0.664],
        },
        Group {
            label: "Small Source",
            runs: vec![("simple-desk-small", 4), ("desk-drawers-small", 4)],
            paper_edges: [906.0, 73.5, 8.1, 28.5, 12.5, 32.5],
            paper_diagonals: [704.5, 61.0, 8.7, 13.0, 48.0],
            paper_errors: [0.015, 0.716],
        },
        Group {
            label: "Long Source",
            runs: vec![("simple-desk-long", 4), ("desk-drawers-long", 4)],
            paper_edges: [1449.0, 114.5, 7.9, 27.5, 30.5, 56.5],
            paper_diagonals: [1366.5, 219.0, 16.0, 65.0, 154.0],
            paper_errors: [0.024, 1.623],
        },
        Group {
            label: "Big Scene",
            runs: vec![("big-scene", 0)],
            paper_edges: [8661.0, 746.0, 8.6, 78.0, 374.0, 294.0],
            paper_diagonals: [8116.0, 776.0, 9.6, 438.0, 338.0],
            paper_errors: [0.004, 0.851],
        },
    ]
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
