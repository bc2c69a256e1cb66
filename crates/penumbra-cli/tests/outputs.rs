//! Where outputs go: non-regular files are written through, symlinks are
//! followed, and commands writing several files leave all or nothing.
#![cfg(unix)]

mod common;

use common::{penumbra, temp_dir};

use std::os::unix::fs::FileTypeExt;
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::Command;

const SCENE: &str = r#"{"polygons": [{"vertices": [[-5,-5,0],[5,-5,0],[5,5,0],[-5,5,0]], "name": "floor"},
    {"vertices": [[0,0,0.5],[1,0,0.5],[0,1,0.5]], "name": "tri"}],
    "light": {"vertices": [[-0.5,-0.5,1],[-0.5,0.5,1],[0.5,0.5,1],[0.5,-0.5,1]], "radiance": 1.0}}"#;

fn scene(dir: &Path) -> String {
    let path = dir.join("scene.json");
    std::fs::write(&path, SCENE).unwrap();
    path.display().to_string()
}

fn render(scene: &str, out: &Path) -> (i32, String, String) {
    penumbra(&[
        "render",
        "--scene",
        scene,
        "--width",
        "8",
        "--height",
        "8",
        "-o",
        out.to_str().unwrap(),
    ])
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_fifo_is_written_through() {
    // A FIFO stands for any non-regular file (a device, `-o /dev/null`): it is
    // opened and written, not replaced by a regular file.
    use std::io::Read;
    use std::os::unix::fs::OpenOptionsExt;
    let dir = temp_dir("fifo");
    let scene = scene(&dir);
    let fifo = dir.join("out.png");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    // A non-blocking reader, so the writer's open does not wait and the test
    // cannot hang if the FIFO were replaced.
    let mut reader = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(&fifo)
        .unwrap();
    let (code, _, err) = render(&scene, &fifo);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo(),
        "the FIFO was replaced"
    );
    let mut png = Vec::new();
    reader.read_to_end(&mut png).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert_eq!(entries(&dir), ["out.png", "scene.json"]);
}

#[test]
fn a_symlink_is_followed_and_stays() {
    let dir = temp_dir("symlink");
    let scene = scene(&dir);
    let (real, link) = (dir.join("real.png"), dir.join("link.png"));
    std::fs::write(&real, b"old").unwrap();
    std::os::unix::fs::symlink("real.png", &link).unwrap();
    let (code, _, err) = render(&scene, &link);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(&std::fs::read(&real).unwrap()[1..4], b"PNG");
    // A dangling link: the file it names is created.
    let (new, dangling) = (dir.join("new.png"), dir.join("dangling.png"));
    std::os::unix::fs::symlink(&new, &dangling).unwrap();
    let (code, _, err) = render(&scene, &dangling);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(&std::fs::read(&new).unwrap()[1..4], b"PNG");
    assert_eq!(
        entries(&dir),
        [
            "dangling.png",
            "link.png",
            "new.png",
            "real.png",
            "scene.json"
        ]
    );
}

#[test]
fn a_socket_is_a_clear_error_and_stays() {
    let dir = temp_dir("socket");
    let scene = scene(&dir);
    let sock = dir.join("out.png");
    let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
    let (code, stdout, err) = render(&scene, &sock);
    assert_ne!(code, 0);
    assert!(stdout.is_empty() && !err.contains("panicked"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains(sock.to_str().unwrap()) && err.contains("cannot write"),
        "{err}"
    );
    assert!(std::fs::symlink_metadata(&sock)
        .unwrap()
        .file_type()
        .is_socket());
}

/// `penumbra` with files limited to `bytes` (as on a full disk: writes fail).
fn with_file_size_limit(args: &[&str], bytes: u64) -> (i32, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_penumbra"));
    cmd.args(args);
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        cmd.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let limit = libc::rlimit {
                rlim_cur: bytes as libc::rlim_t,
                rlim_max: bytes as libc::rlim_t,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let out = cmd.output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn mesh_leaves_nothing_when_a_write_fails() {
    let dir = temp_dir("mesh-full");
    let target = dir.join("out");
    let t = target.to_str().unwrap();
    // The SVGs and mesh.glb of the Cornell box fit in 100 kB, mesh.json does not.
    let (code, err) = with_file_size_limit(&["mesh", "--scene", "cornell-box", "-o", t], 100_000);
    assert_ne!(code, 0);
    assert!(
        err.contains("mesh.json") && err.contains("cannot write") && !err.contains("panicked"),
        "{err}"
    );
    assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));
    // An earlier output stays as it was when the new one fails.
    let (code, _, err) = penumbra(&["mesh", "--scene", "cornell-box", "-o", t]);
    assert_eq!(code, 0, "{err}");
    let stats = std::fs::read(target.join("stats.json")).unwrap();
    let (code, _) = with_file_size_limit(&["mesh", "--scene", "cornell-box", "-o", t], 100_000);
    assert_ne!(code, 0);
    assert_eq!(std::fs::read(target.join("stats.json")).unwrap(), stats);
    assert_eq!(entries(&target.join("receivers")).len(), 16);
    assert_eq!(entries(&dir), ["out"]);
}

#[test]
fn mesh_replaces_its_own_output_and_nothing_else() {
    let dir = temp_dir("mesh-rerun");
    let target = dir.join("out");
    let t = target.to_str().unwrap();
    std::fs::create_dir_all(target.join("receivers")).unwrap();
    std::fs::write(target.join("receivers/receiver-9999.svg"), "stale").unwrap();
    std::fs::write(target.join("stats.json"), "stale").unwrap();
    let (code, _, err) = penumbra(&["mesh", "--scene", "cornell-box", "-o", t]);
    assert_eq!(code, 0, "{err}");
    assert!(!target.join("receivers/receiver-9999.svg").exists());
    assert_eq!(entries(&target.join("receivers")).len(), 16);
    assert_ne!(std::fs::read(target.join("stats.json")).unwrap(), b"stale");
    assert_eq!(entries(&dir), ["out"]);
    // A directory holding other files is refused and left alone.
    std::fs::write(target.join("notes.txt"), "mine").unwrap();
    let (code, stdout, err) = penumbra(&["mesh", "--scene", "cornell-box", "-o", t]);
    assert_ne!(code, 0);
    assert!(
        stdout.is_empty() && err.trim_end().lines().count() == 1,
        "{err}"
    );
    assert!(err.contains(t) && err.contains("notes.txt"), "{err}");
    assert_eq!(std::fs::read(target.join("notes.txt")).unwrap(), b"mine");
    assert_eq!(entries(&target.join("receivers")).len(), 16);
    assert_eq!(entries(&dir), ["out"]);
    // A symlink to a directory: the directory is replaced, the link stays.
    let (real, link) = (dir.join("real"), dir.join("link"));
    std::fs::create_dir(&real).unwrap();
    std::os::unix::fs::symlink("real", &link).unwrap();
    let (code, _, err) = penumbra(&[
        "mesh",
        "--scene",
        "cornell-box",
        "-o",
        link.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(real.join("stats.json").is_file());
    assert_eq!(entries(&dir), ["link", "out", "real"]);
}

#[test]
fn a_failed_study_leaves_no_directory() {
    let dir = temp_dir("study-fail");
    let target = dir.join("a/b/study");
    let out = Command::new(env!("CARGO_BIN_EXE_penumbra"))
        .args([
            "study",
            "--scene",
            "simple-desk",
            "-o",
            target.to_str().unwrap(),
        ])
        .env("PENUMBRA_FAULT_RECEIVER", "0")
        .output()
        .unwrap();
    assert_ne!(out.status.code(), Some(0));
    assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));
}

#[test]
fn plot_line_writes_no_plot_when_the_render_cannot_be_written() {
    let dir = temp_dir("plot-render-fail");
    let plot = dir.join("p.png");
    let (code, _, err) = penumbra(&[
        "plot-line",
        "--scene",
        "simple-desk",
        "--from",
        "0.5,0,0.9",
        "--to",
        "1,0,0.9",
        "--samples",
        "20",
        "-o",
        plot.to_str().unwrap(),
        "--render",
        "/nonexistent/dir/r.png",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("/nonexistent/dir/r.png"), "{err}");
    assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));
}
