//! Shared helpers of the command tests.
#![allow(dead_code)]

use std::process::Command;

/// Run `penumbra` with arguments: exit code, standard output, standard error.
pub fn penumbra(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_penumbra"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh temporary directory for one test.
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("penumbra-tests-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The largest difference of one colour channel between two PNG images of
/// the same size, and whether the first has a pixel whose red channel
/// exceeds `lit` (so that two black images do not pass for equal).
pub fn channel_difference(a: &std::path::Path, b: &std::path::Path, lit: u8) -> (i32, bool) {
    let (a, b) = (
        image::open(a).unwrap().to_rgb8(),
        image::open(b).unwrap().to_rgb8(),
    );
    assert_eq!(a.dimensions(), b.dimensions(), "the images differ in size");
    let worst = a
        .pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..3).map(move |c| (p[c] as i32 - q[c] as i32).abs()))
        .max()
        .unwrap_or(0);
    (worst, a.pixels().any(|p| p[0] > lit))
}

/// Run `command` on `--scene scene` with each case's extra arguments into
/// a fresh directory: each must fail with a message containing its needle,
/// without a panic, and without writing `written` into the directory.
pub fn assert_each_refused(command: &str, scene: &str, cases: &[(Vec<&str>, &str)], written: &str) {
    for (args, needle) in cases {
        let dir = temp_dir(&format!("{command}-bad"));
        let mut all = vec![command, "--scene", scene, "-o", dir.to_str().unwrap()];
        all.extend(args);
        let (code, _, err) = penumbra(&all);
        assert_ne!(code, 0, "{args:?}");
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
        assert!(!dir.join(written).exists(), "{args:?} wrote output");
    }
}
