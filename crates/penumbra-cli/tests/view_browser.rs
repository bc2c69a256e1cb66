//! `penumbra view` in a real headless Chromium (Debian's `chromium` and
//! `chromium-driver`, installed by `.ci/run`), driven over WebDriver: the
//! page loads without errors, draws the scene, answers a click on a known
//! penumbra point with the API's numbers, and redraws when a family of
//! edges is switched off.
//!
//! With `PENUMBRA_VIEW_SHOTS=DIR` the tests also save their screenshots
//! there (the README's pictures are made this way).

mod viewer;

use std::io::Cursor;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use base64::Engine;
use image::RgbaImage;
use serde_json::{json, Value};
use viewer::{numbers, request, ViewServer};

const CHROMIUM: &str = "/usr/bin/chromium";
const CHROMEDRIVER: &str = "/usr/bin/chromedriver";
const WIDTH: u32 = 1280;
const HEIGHT: u32 = 800;

/// A ChromeDriver with one headless Chromium session, both ended when dropped.
struct Browser {
    driver: Child,
    port: u16,
    session: String,
}

impl Browser {
    fn start() -> Browser {
        for path in [CHROMIUM, CHROMEDRIVER] {
            assert!(
                std::path::Path::new(path).exists(),
                "{path} is missing: install Debian's chromium and chromium-driver (`.ci/run` does)"
            );
        }
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let driver = Command::new(CHROMEDRIVER)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let start = Instant::now();
        while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "chromedriver did not listen"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        let profile = std::env::temp_dir().join(format!("penumbra-view-chromium-{port}"));
        let args = [
            "--headless=new".to_string(),
            "--no-sandbox".into(),
            "--disable-dev-shm-usage".into(),
            // WebGL without a GPU: ANGLE on SwiftShader.
            "--use-angle=swiftshader".into(),
            "--enable-unsafe-swiftshader".into(),
            // The machine's network is closed: no background connections.
            "--disable-background-networking".into(),
            "--disable-component-update".into(),
            "--disable-sync".into(),
            "--no-first-run".into(),
            format!("--window-size={WIDTH},{HEIGHT}"),
            format!("--user-data-dir={}", profile.display()),
        ];
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
            "goog:loggingPrefs": {"browser": "ALL"},
        }}});
        let mut browser = Browser {
            driver,
            port,
            session: String::new(),
        };
        let v = browser.call("POST", "/session", Some(caps));
        browser.session = v["sessionId"]
            .as_str()
            .unwrap_or_else(|| panic!("no session: {v}"))
            .to_string();
        browser
    }

    /// One WebDriver command: its `value`.
    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let body = body.map(|b| b.to_string());
        let (status, bytes) = request(self.port, method, path, body.as_deref().map(str::as_bytes));
        let v: Value = serde_json::from_slice(&bytes).expect("WebDriver answers JSON");
        assert_eq!(status, 200, "WebDriver {method} {path}: {v}");
        v["value"].clone()
    }

    fn session(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        self.call(method, &format!("/session/{}{path}", self.session), body)
    }

    fn goto(&self, url: &str) {
        self.session("POST", "/url", Some(json!({"url": url})));
    }

    fn exec(&self, script: &str, args: Value) -> Value {
        self.session(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": args})),
        )
    }

    /// Wait until `script` returns true.
    fn wait_for(&self, script: &str, what: &str, timeout: Duration) {
        let start = Instant::now();
        while self.exec(script, json!([])) != json!(true) {
            let errors = self.exec(
                "return [window.__viewerErrors || [], document.getElementById('toast')?.textContent,
                         document.getElementById('status')?.textContent]",
                json!([]),
            );
            assert!(
                start.elapsed() < timeout,
                "{what}: not within {timeout:?} (page errors, message and status: {errors})"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    fn screenshot(&self) -> RgbaImage {
        let b64 = self.session("GET", "/screenshot", None);
        let png = base64::engine::general_purpose::STANDARD
            .decode(b64.as_str().expect("base64 text"))
            .expect("base64 PNG");
        image::load(Cursor::new(png), image::ImageFormat::Png)
            .expect("a PNG")
            .to_rgba8()
    }

    /// A screenshot once the page has redrawn after a change (it renders on
    /// the next animation frame).
    fn settled_screenshot(&self) -> RgbaImage {
        std::thread::sleep(Duration::from_millis(500));
        self.screenshot()
    }

    /// A real mouse click at viewport pixel (x, y).
    fn click_at(&self, x: f64, y: f64) {
        let (x, y) = (x.round() as i64, y.round() as i64);
        self.session(
            "POST",
            "/actions",
            Some(json!({"actions": [{"type": "pointer", "id": "mouse",
                "parameters": {"pointerType": "mouse"},
                "actions": [
                    {"type": "pointerMove", "duration": 0, "x": x, "y": y, "origin": "viewport"},
                    {"type": "pointerDown", "button": 0},
                    {"type": "pointerUp", "button": 0}]}]})),
        );
        self.session("DELETE", "/actions", None);
    }

    fn click_css(&self, selector: &str) {
        let e = self.session(
            "POST",
            "/element",
            Some(json!({"using": "css selector", "value": selector})),
        );
        let id = e
            .as_object()
            .and_then(|o| o.values().next())
            .and_then(Value::as_str)
            .unwrap_or_else(|| panic!("no element {selector}: {e}"))
            .to_string();
        self.session("POST", &format!("/element/{id}/click"), Some(json!({})));
    }

    /// The page's console messages at level SEVERE.
    fn console_errors(&self) -> Vec<String> {
        self.session("POST", "/se/log", Some(json!({"type": "browser"})))
            .as_array()
            .cloned()
            .unwrap_or_default()
            .iter()
            .filter(|e| e["level"] == "SEVERE")
            .map(|e| e["message"].as_str().unwrap_or_default().to_string())
            .collect()
    }

    /// Open the viewer and wait for its first mesh to be drawn.
    fn open(&self, server: &ViewServer) {
        self.goto(&server.url);
        self.wait_for(
            "return !!(window.__viewer && window.__viewer.state.ready)",
            "the page draws its mesh",
            Duration::from_secs(180),
        );
        self.assert_no_errors();
    }

    fn assert_no_errors(&self) {
        let page = self.exec("return window.__viewerErrors", json!([]));
        assert_eq!(page, json!([]), "errors in the page");
        assert_eq!(
            self.console_errors(),
            Vec::<String>::new(),
            "console errors"
        );
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = request(
                self.port,
                "DELETE",
                &format!("/session/{}", self.session),
                None,
            );
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

fn save(img: &RgbaImage, name: &str) {
    if let Ok(dir) = std::env::var("PENUMBRA_VIEW_SHOTS") {
        let path = std::path::Path::new(&dir).join(name);
        img.save(&path).expect("screenshot saved");
        eprintln!("saved {}", path.display());
    }
}

/// Share of pixels unlike the page's background, and the standard deviation
/// of luminance: a blank or failed canvas has both near 0.
fn picture_statistics(img: &RgbaImage) -> (f64, f64) {
    let background = [0x1d, 0x1f, 0x24];
    let n = (img.width() * img.height()) as f64;
    let mut unlike = 0.0;
    let (mut sum, mut sum2) = (0.0, 0.0);
    for p in img.pixels() {
        let d: i32 = (0..3).map(|k| (p[k] as i32 - background[k]).abs()).sum();
        if d > 24 {
            unlike += 1.0;
        }
        let y = 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64;
        sum += y;
        sum2 += y * y;
    }
    (unlike / n, (sum2 / n - (sum / n).powi(2)).max(0.0).sqrt())
}

fn differing_pixels(a: &RgbaImage, b: &RgbaImage) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|k| p[k] != q[k]))
        .count()
}

/// Centroids of the drawn triangles of penumbra faces on receiver polygon
/// `polygon`, with their face, largest faces first.
fn penumbra_targets(mesh: &Value, polygon: u64) -> Vec<([f64; 3], u64)> {
    let r = mesh["receivers"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["polygon"] == polygon)
        .expect("the receiver is meshed");
    let faces = r["faces"].as_array().unwrap();
    let (pos, tri) = (numbers(&r["vertices"]), numbers(&r["triangles"]));
    let mut targets: Vec<(f64, [f64; 3], u64)> = r["triangle_face"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, f)| faces[f.as_u64().unwrap() as usize]["class"] == "penumbra")
        .map(|(t, f)| {
            let v = |c: usize, k: usize| pos[3 * tri[3 * t + c] as usize + k];
            let area = faces[f.as_u64().unwrap() as usize]["area"]
                .as_f64()
                .unwrap();
            let centroid = [0, 1, 2].map(|k| (v(0, k) + v(1, k) + v(2, k)) / 3.0);
            (area, centroid, f.as_u64().unwrap())
        })
        .collect();
    targets.sort_by(|a, b| b.0.total_cmp(&a.0));
    targets.into_iter().map(|t| (t.1, t.2)).collect()
}

/// Click each target until one is answered on its receiver in the
/// penumbra (a target may be hidden behind something from this view);
/// returns the page's answer.
fn click_penumbra(browser: &Browser, targets: &[([f64; 3], u64)], diameter: f64) -> Value {
    for (k, (p, face)) in targets.iter().take(40).enumerate() {
        let at = browser.exec("return window.__viewer.screenOf(arguments[0])", json!([p]));
        let (x, y) = (at[0].as_f64().unwrap(), at[1].as_f64().unwrap());
        // Inside the window and clear of the toolbar, legend and side panel.
        let clear = x > 360.0 && x < 900.0 && y > 40.0 && y < 720.0;
        if !clear {
            continue;
        }
        browser.exec(
            "window.__viewer.state.picked = null; return true",
            json!([]),
        );
        browser.click_at(x, y);
        browser.wait_for(
            "return window.__viewer.state.picked !== null",
            &format!("an answer to click {k}"),
            Duration::from_secs(60),
        );
        let picked = browser.exec("return window.__viewer.state.picked", json!([]));
        let q: Vec<f64> = picked["point"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let d = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)).sqrt();
        // The click lands where it was aimed (within a pixel's width or so,
        // and the drawing's lift), in the face of the triangle aimed at.
        if d < 2e-3 * diameter {
            assert_eq!(picked["class"], "penumbra", "{picked}");
            assert_eq!(picked["face"], *face, "the face clicked: {picked}");
            assert_eq!(picked["receiver"], 0);
            return picked;
        }
    }
    panic!("no click landed on a penumbra face of the receiver");
}

#[test]
fn the_page_draws_answers_a_click_and_toggles_edges() {
    let server = ViewServer::start(&["--scene", "simple-desk"], Duration::from_secs(300));
    let browser = Browser::start();
    browser.open(&server);

    let shot = browser.screenshot();
    let viewport = browser.exec(
        "return [window.innerWidth * devicePixelRatio, window.innerHeight * devicePixelRatio]",
        json!([]),
    );
    assert_eq!(
        json!([shot.width(), shot.height()]),
        viewport,
        "a screenshot of the page"
    );
    let (drawn, spread) = picture_statistics(&shot);
    assert!(
        drawn > 0.3,
        "only {:.1}% of the picture is drawn",
        100.0 * drawn
    );
    assert!(
        spread > 10.0,
        "a flat picture (luminance deviation {spread:.1})"
    );

    // A click on a penumbra point of the floor: the panel shows the API's numbers.
    let (_, mesh) = server.get_json("/api/mesh");
    let (_, scene) = server.get_json("/api/scene");
    let diameter = scene["diameter"].as_f64().unwrap();
    let picked = click_penumbra(&browser, &penumbra_targets(&mesh, 0), diameter);
    let (status, api) = server.post_json(
        "/api/point",
        &json!({"point": picked["point"], "receiver": picked["receiver"]}),
    );
    assert_eq!(status, 200, "{api}");
    let (a, b) = (
        picked["irradiance"].as_f64().unwrap(),
        api["irradiance"].as_f64().unwrap(),
    );
    assert!((a - b).abs() <= 1e-12 * b.abs(), "page {a} vs API {b}");
    assert_eq!(picked["backprojection"], api["backprojection"]);
    let panel = browser.exec(
        "const t = document.getElementById('point-table').innerText;
         return [!document.getElementById('side').classList.contains('hidden'),
                 t.includes(window.__viewer.state.picked.irradiance.toPrecision(10)),
                 t.includes('penumbra')]",
        json!([]),
    );
    assert_eq!(
        panel,
        json!([true, true, true]),
        "the panel shows the answer"
    );
    // The backprojection is drawn: the visible part of the light is filled.
    let lit = browser.exec(
        "const c = document.getElementById('bp-canvas');
         const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
         let n = 0;
         for (let i = 0; i < d.length; i += 4) if (d[i] > 240 && d[i+1] > 200 && d[i+1] < 230 && d[i+2] < 110) n++;
         return n",
        json!([]),
    );
    assert!(
        lit.as_u64().unwrap() > 100,
        "no visible part drawn on the light ({lit} pixels)"
    );
    let with_panel = browser.screenshot();
    save(&with_panel, "view-simple-desk.png");

    // Switching the EEE edges off changes the picture, and only that does.
    let eee: usize = mesh["receivers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["edges"]["EEE"].as_array().unwrap().len())
        .sum();
    assert!(eee > 0, "Simple Desk has EEE edges");
    let before = browser.screenshot();
    browser.click_css("#edges-EEE");
    browser.wait_for(
        "return !document.getElementById('edges-EEE').checked",
        "the EEE box unchecked",
        Duration::from_secs(10),
    );
    let after = browser.settled_screenshot();
    let changed = differing_pixels(&before, &after);
    assert!(changed > 20, "hiding EEE edges changed {changed} pixels");
    browser.click_css("#edges-EEE");
    let again = browser.settled_screenshot();
    assert!(
        differing_pixels(&before, &again) < changed / 4,
        "showing them again restores the picture"
    );
    browser.assert_no_errors();

    // The line tool: two real clicks on the floor, the plot of the API's profile.
    let from = browser.exec(
        "return window.__viewer.screenOf(arguments[0])",
        json!([picked["point"]]),
    );
    let (x0, y0) = (from[0].as_f64().unwrap(), from[1].as_f64().unwrap());
    let end = [
        (-120.0, -40.0),
        (120.0, -40.0),
        (-80.0, 60.0),
        (80.0, 60.0),
        (0.0, -90.0),
    ]
    .iter()
    .map(|(dx, dy)| (x0 + dx, y0 + dy))
    .find(|&(x, y)| {
        let s = browser.exec(
            "return window.__viewer.surfaceAt(arguments[0], arguments[1])",
            json!([x, y]),
        );
        s["receiver"] == 0 && x > 360.0 && x < 900.0 && y > 40.0 && y < 600.0
    })
    .expect("a second floor point near the first");
    let aimed = |x: f64, y: f64| -> [f64; 3] {
        let s = browser.exec(
            "return window.__viewer.surfaceAt(arguments[0], arguments[1]).point",
            json!([x, y]),
        );
        [0, 1, 2].map(|k| s[k].as_f64().unwrap())
    };
    // Clicks land on whole pixels.
    let (x0, y0, end) = (x0.round(), y0.round(), (end.0.round(), end.1.round()));
    let (a, b) = (aimed(x0, y0), aimed(end.0, end.1));
    browser.click_css("#line-tool");
    browser.click_at(x0, y0);
    browser.click_at(end.0, end.1);
    browser.wait_for(
        "return window.__viewer.state.line !== null",
        "the line profile",
        Duration::from_secs(60),
    );
    let line = browser.exec("return window.__viewer.state.line", json!([]));
    // Its ends are the points clicked, projected onto the floor.
    for (end, clicked) in [(&line["from"], a), (&line["to"], b)] {
        let e: Vec<f64> = (0..3).map(|k| end[k].as_f64().unwrap()).collect();
        let gap = ((e[0] - clicked[0]).powi(2) + (e[2] - clicked[2]).powi(2)).sqrt();
        assert!(
            gap < 1e-5 * diameter && e[1] == 0.0,
            "line end {end} for a click at {clicked:?}"
        );
    }
    // The plot is drawn: its curves' colours are on the canvas.
    let curve = browser.exec(
        "const c = document.getElementById('line-canvas');
         const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
         let n = 0;
         for (let i = 0; i < d.length; i += 4) if (d[i] < 80 && d[i+1] > 70 && d[i+1] < 130 && d[i+2] > 160) n++;
         return n",
        json!([]),
    );
    assert!(
        curve.as_u64().unwrap() > 50,
        "no curve of I on the plot ({curve} pixels)"
    );
    let (status, api) = server.post_json(
        "/api/line",
        &json!({"from": line["from"], "to": line["to"], "samples": 400}),
    );
    assert_eq!(status, 200, "{api}");
    assert_eq!(
        line["irradiance"], api["irradiance"],
        "the page plots the API's profile"
    );
    let plotted = browser.exec(
        "return !document.getElementById('line-panel').classList.contains('hidden')",
        json!([]),
    );
    assert_eq!(plotted, json!(true), "the plot is shown");
    save(&browser.screenshot(), "view-simple-desk-line.png");

    // Another built-in light position: the page re-meshes and redraws.
    let before = browser.screenshot();
    browser.click_css("#light-position option[value='3']");
    browser.wait_for(
        "return document.body.dataset.generation === '1'",
        "the mesh for light position 3",
        Duration::from_secs(300),
    );
    let after = browser.settled_screenshot();
    assert!(
        differing_pixels(&before, &after) > (WIDTH * HEIGHT / 20) as usize,
        "the picture changed with the light"
    );
    let (_, s) = server.get_json("/api/scene");
    assert_eq!(s["light_position"], 3);
    browser.assert_no_errors();
}

#[test]
fn big_scene_loads_and_draws() {
    let server = ViewServer::start(&["--scene", "big-scene"], Duration::from_secs(600));
    let browser = Browser::start();
    browser.open(&server);
    let ms = browser.exec("return window.__viewer.state.meshLoadMs", json!([]));
    let (_, mesh) = server.get_json("/api/mesh");
    let faces: usize = mesh["receivers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["faces"].as_array().unwrap().len())
        .sum();
    // Reported, not asserted (README, Viewer): machines here are noisy.
    eprintln!(
        "big-scene: {faces} faces, {} bytes of mesh JSON, fetched and drawn in {ms} ms",
        server.get("/api/mesh").1.len()
    );
    let shot = browser.screenshot();
    let (drawn, spread) = picture_statistics(&shot);
    assert!(
        drawn > 0.3 && spread > 10.0,
        "blank picture ({drawn}, {spread})"
    );
    let diameter = server.get_json("/api/scene").1["diameter"]
        .as_f64()
        .unwrap();
    let picked = click_penumbra(&browser, &penumbra_targets(&mesh, 0), diameter);
    assert_eq!(picked["class"], "penumbra");
    save(&browser.screenshot(), "view-big-scene.png");
    browser.assert_no_errors();
}
