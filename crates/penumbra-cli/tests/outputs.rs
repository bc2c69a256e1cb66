//! Where outputs go: non-regular files are written through, symlinks are
//! followed.
#![cfg(unix)]

mod common;

use common::{penumbra, temp_dir};

use std::os::unix::fs::FileTypeExt;
use std::path::Path;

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
