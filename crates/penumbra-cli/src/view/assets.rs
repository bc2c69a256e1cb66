//! The page's files, compiled into the binary so that the viewer needs no
//! network and no files beside the executable: the page, its script and
//! style, and three.js (vendored from its npm release, MIT licence, in
//! `assets/view/vendor/three/`).

/// One file served as it is.
pub struct Asset {
    /// The `Content-Type` it is served with.
    pub content_type: &'static str,
    /// Its bytes.
    pub bytes: &'static [u8],
}

const HTML: &str = "text/html; charset=utf-8";
const JS: &str = "text/javascript; charset=utf-8";
const CSS: &str = "text/css; charset=utf-8";
const TEXT: &str = "text/plain; charset=utf-8";

/// Every served file by its path.
const ASSETS: &[(&str, Asset)] = &[
    (
        "/",
        asset(HTML, include_bytes!("../../assets/view/index.html")),
    ),
    (
        "/index.html",
        asset(HTML, include_bytes!("../../assets/view/index.html")),
    ),
    (
        "/viewer.js",
        asset(JS, include_bytes!("../../assets/view/viewer.js")),
    ),
    (
        "/viewer.css",
        asset(CSS, include_bytes!("../../assets/view/viewer.css")),
    ),
    (
        "/vendor/three/three.module.js",
        asset(
            JS,
            include_bytes!("../../assets/view/vendor/three/three.module.js"),
        ),
    ),
    (
        "/vendor/three/three.core.js",
        asset(
            JS,
            include_bytes!("../../assets/view/vendor/three/three.core.js"),
        ),
    ),
    (
        "/vendor/three/OrbitControls.js",
        asset(
            JS,
            include_bytes!("../../assets/view/vendor/three/OrbitControls.js"),
        ),
    ),
    (
        "/vendor/three/LICENSE",
        asset(
            TEXT,
            include_bytes!("../../assets/view/vendor/three/LICENSE"),
        ),
    ),
];

const fn asset(content_type: &'static str, bytes: &'static [u8]) -> Asset {
    Asset {
        content_type,
        bytes,
    }
}

/// The file served at `path`, if there is one.
pub fn find(path: &str) -> Option<&'static Asset> {
    ASSETS.iter().find(|(p, _)| *p == path).map(|(_, a)| a)
}
