//! The viewer's HTTP server: one `tiny_http` listener on 127.0.0.1, each
//! request answered on a thread of its own (so a slow client holds up no
//! other), routed to a page asset or to an endpoint of [`super::api`], and
//! re-meshing in the background when the light moves.
//!
//! A request never takes the server down: malformed input gets a 4xx with a
//! JSON message; a panic inside a handler, or inside a re-mesh, is caught
//! and reported (a 500, or `error` in `/api/status`), and the server goes on.
//! Requests naming another host, or sent by a page of another origin, are
//! refused, so that no web page can drive the viewer.

use std::io::{Cursor, Read};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use anyhow::{bail, Result};
use penumbra::mesh;
use serde_json::{json, Value};
use tiny_http::{Header, Method, Request, Response, Server, StatusCode};

use super::api::{self, ApiError, Snapshot};
use super::assets;
use crate::scene_arg::SceneSource;

/// Largest request body accepted (a light or a query is a few hundred bytes).
const MAX_BODY: u64 = 1 << 20;
/// Most of an oversized body read (and dropped) before answering it.
const DRAIN: u64 = 64 << 20;
/// Most requests answered at once; more get a 503.
const MAX_IN_FLIGHT: usize = 64;

/// Where a background re-mesh stands.
#[derive(Default)]
struct Job {
    /// Whether a mesh is being built.
    running: bool,
    /// The generation of the mesh being built or last built.
    generation: u64,
    /// Receivers meshed so far, and in all.
    done: Arc<AtomicU64>,
    total: u64,
    /// Why the last re-mesh failed, if it did.
    error: Option<String>,
}

/// What the server serves, behind one lock: the snapshot and the re-mesh
/// job change together, so `/api/status` never reports a finished job with
/// the old mesh.
struct State {
    current: Arc<Snapshot>,
    job: Job,
}

/// The viewer's state, shared by the request threads.
pub struct Viewer {
    source: SceneSource,
    port: u16,
    state: Mutex<State>,
}

impl Viewer {
    /// A viewer on `port` serving `first`, relighting `source` on request.
    pub fn new(source: SceneSource, port: u16, first: Snapshot) -> Arc<Viewer> {
        let generation = first.generation;
        Arc::new(Viewer {
            source,
            port,
            state: Mutex::new(State {
                current: Arc::new(first),
                job: Job {
                    generation,
                    ..Job::default()
                },
            }),
        })
    }

    fn state(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn snapshot(&self) -> Arc<Snapshot> {
        Arc::clone(&self.state().current)
    }
}

/// Bind 127.0.0.1:`port` (0: any free port), with a clear error when the
/// port is taken.
pub fn bind(port: u16) -> Result<(Server, u16)> {
    let server = match Server::http(("127.0.0.1", port)) {
        Ok(s) => s,
        Err(e) => {
            let in_use = e
                .downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::AddrInUse);
            if in_use {
                bail!("127.0.0.1:{port} is in use; choose another port with --port (0 picks a free one)");
            }
            bail!("cannot listen on 127.0.0.1:{port}: {e}");
        }
    };
    let bound = server
        .server_addr()
        .to_ip()
        .map(|a| a.port())
        .unwrap_or(port);
    Ok((server, bound))
}

/// Serve until `stop` is set (by Ctrl-C), then return without waiting for
/// requests under way (the process ends with them).
pub fn serve(server: Server, viewer: Arc<Viewer>, stop: Arc<AtomicBool>) {
    let in_flight = Arc::new(AtomicUsize::new(0));
    while !stop.load(Ordering::SeqCst) {
        let request = match server.recv_timeout(Duration::from_millis(200)) {
            Ok(Some(r)) => r,
            Ok(None) => continue,
            Err(e) => {
                eprintln!("warning: view: receiving a request: {e}");
                continue;
            }
        };
        if in_flight.fetch_add(1, Ordering::SeqCst) >= MAX_IN_FLIGHT {
            in_flight.fetch_sub(1, Ordering::SeqCst);
            let busy = ApiError {
                status: 503,
                message: format!("over {MAX_IN_FLIGHT} requests under way; retry"),
            };
            respond(request, Reply::error(&busy));
            continue;
        }
        let (viewer, in_flight) = (viewer.clone(), in_flight.clone());
        std::thread::spawn(move || {
            answer(&viewer, request);
            in_flight.fetch_sub(1, Ordering::SeqCst);
        });
    }
}

/// What a request is answered with.
struct Reply {
    status: u16,
    content_type: &'static str,
    body: Arc<[u8]>,
    allow: Option<&'static str>,
}

impl Reply {
    fn json(status: u16, v: &Value) -> Reply {
        Reply {
            status,
            content_type: "application/json",
            body: serde_json::to_vec(v).expect("JSON of plain values").into(),
            allow: None,
        }
    }
    fn error(e: &ApiError) -> Reply {
        Reply::json(e.status, &json!({"error": e.message}))
    }
}

fn header(name: &str, value: &str) -> Header {
    Header::from_bytes(name.as_bytes(), value.as_bytes()).expect("plain ASCII header")
}

fn respond(request: Request, reply: Reply) {
    let (method, path) = (request.method().clone(), request.url().to_string());
    let mut headers = vec![
        header("Content-Type", reply.content_type),
        header("Cache-Control", "no-store"),
    ];
    if let Some(allow) = reply.allow {
        headers.push(header("Allow", allow));
    }
    let length = reply.body.len();
    let response = Response::new(
        StatusCode(reply.status),
        headers,
        Cursor::new(reply.body),
        Some(length),
        None,
    );
    if let Err(e) = request.respond(response) {
        eprintln!("warning: view: answering {method} {path}: {e}");
    }
}

fn answer(viewer: &Arc<Viewer>, mut request: Request) {
    let method = request.method().clone();
    let path = request.url().split('?').next().unwrap_or("").to_string();
    let refused = foreign(viewer.port, &request);
    let mut bytes = Vec::new();
    let reader = request.as_reader();
    let read = reader.take(MAX_BODY + 1).read_to_end(&mut bytes);
    // Drain (a bounded amount of) what is left of an oversized body, so the
    // client reads our 413 rather than a reset connection.
    let _ = std::io::copy(&mut reader.take(DRAIN), &mut std::io::sink());
    let reply = if let Some(e) = refused {
        Reply::error(&e)
    } else if read.is_err() {
        Reply::error(&ApiError::bad("could not read the request body"))
    } else if bytes.len() as u64 > MAX_BODY {
        Reply::error(&ApiError {
            status: 413,
            message: format!("request body over {MAX_BODY} bytes"),
        })
    } else {
        catch_unwind(AssertUnwindSafe(|| route(viewer, &method, &path, &bytes))).unwrap_or_else(
            |_| {
                Reply::error(&ApiError {
                    status: 500,
                    message: format!("internal error answering {method} {path} (reported on the server's terminal); the server goes on"),
                })
            },
        )
    };
    respond(request, reply);
}

/// Why a request is refused before it is read, if it is: a `Host` that is
/// not this server (a DNS-rebinding page), an `Origin` of another site, or a
/// POST that is not JSON (a cross-site form or `text/plain` fetch, which a
/// browser sends without asking first).
fn foreign(port: u16, request: &Request) -> Option<ApiError> {
    let value = |name: &'static str| {
        request
            .headers()
            .iter()
            .find(|h| h.field.equiv(name))
            .map(|h| h.value.as_str().to_ascii_lowercase())
    };
    let ours = |host: &str| {
        [format!("127.0.0.1:{port}"), format!("localhost:{port}")].contains(&host.to_string())
    };
    let forbidden = |message: String| {
        Some(ApiError {
            status: 403,
            message,
        })
    };
    if let Some(host) = value("Host").filter(|h| !ours(h)) {
        return forbidden(format!("Host {host} is not this viewer (127.0.0.1:{port})"));
    }
    if let Some(origin) = value("Origin") {
        if !origin.strip_prefix("http://").is_some_and(ours) {
            return forbidden(format!(
                "requests from {origin} are refused; open the viewer at http://127.0.0.1:{port}/"
            ));
        }
    }
    let json = value("Content-Type").is_some_and(|t| t.starts_with("application/json"));
    if *request.method() == Method::Post && !json {
        return Some(ApiError {
            status: 415,
            message: "send the request body as Content-Type: application/json".into(),
        });
    }
    None
}

fn route(viewer: &Arc<Viewer>, method: &Method, path: &str, bytes: &[u8]) -> Reply {
    if let Some(asset) = assets::find(path) {
        return match method {
            Method::Get | Method::Head => Reply {
                status: 200,
                content_type: asset.content_type,
                body: asset.bytes.into(),
                allow: None,
            },
            _ => not_allowed(method, path, "GET, HEAD"),
        };
    }
    let s = viewer.snapshot();
    let result = match (method, path) {
        (Method::Get | Method::Head, "/api/scene") => Ok(api::scene_json(&s)),
        (Method::Get | Method::Head, "/api/mesh") => {
            return Reply {
                status: 200,
                content_type: "application/json",
                body: s.mesh_body.clone(),
                allow: None,
            }
        }
        (Method::Get | Method::Head, "/api/status") => Ok(status(viewer)),
        (Method::Post, "/api/point") => api::point(&s, bytes),
        (Method::Post, "/api/line") => api::line(&s, bytes),
        (Method::Post, "/api/light") => relight(viewer, &s, bytes),
        (_, "/api/scene" | "/api/mesh" | "/api/status") => {
            return not_allowed(method, path, "GET, HEAD")
        }
        (_, "/api/point" | "/api/line" | "/api/light") => {
            return not_allowed(method, path, "POST")
        }
        _ => Err(ApiError {
            status: 404,
            message: format!("no such page or endpoint: {path} (the API is under /api: scene, mesh, status, point, line, light)"),
        }),
    };
    match result {
        Ok(v) if path == "/api/light" => Reply::json(202, &v),
        Ok(v) => Reply::json(200, &v),
        Err(e) => Reply::error(&e),
    }
}

fn not_allowed(method: &Method, path: &str, allowed: &'static str) -> Reply {
    Reply {
        allow: Some(allowed),
        ..Reply::error(&ApiError {
            status: 405,
            message: format!("{method} {path}: use {allowed}"),
        })
    }
}

/// `GET /api/status`: the generation served, the re-mesh under way if any,
/// and why the last one failed if it did.
fn status(viewer: &Viewer) -> Value {
    let state = viewer.state();
    let job = &state.job;
    json!({
        "generation": state.current.generation,
        "meshing": job.running,
        "target_generation": job.generation,
        "done": job.done.load(Ordering::SeqCst),
        "total": job.total,
        "error": job.error,
    })
}

fn busy() -> ApiError {
    ApiError {
        status: 409,
        message: "a mesh is being built already; poll /api/status until it is done".into(),
    }
}

/// `POST /api/light`: check the new light, then mesh the relit scene on a
/// thread of its own; the old mesh is served until the new one is ready.
fn relight(viewer: &Arc<Viewer>, s: &Snapshot, bytes: &[u8]) -> Result<Value, ApiError> {
    let relit = api::relight(s, &viewer.source, bytes)?;
    if viewer.state().job.running {
        return Err(busy());
    }
    // Building validates the light; done outside the lock, which status
    // requests take.
    let scene = viewer
        .source
        .build(relit.description)
        .map_err(|e| ApiError::bad(format!("{e:#}")))?;
    let pieces = scene.lights().len();
    if pieces != 1 {
        return Err(ApiError::bad(format!(
            "the viewer meshes one convex light, and this light is {pieces} convex pieces (it is not convex)"
        )));
    }
    let (generation, done) = {
        let mut state = viewer.state();
        let job = &mut state.job;
        if job.running {
            return Err(busy());
        }
        *job = Job {
            running: true,
            generation: job.generation + 1,
            done: Arc::new(AtomicU64::new(0)),
            total: scene.polygons().len() as u64,
            error: None,
        };
        (job.generation, job.done.clone())
    };
    let (position, positions) = (relit.position, s.light_positions);
    let viewer = Arc::clone(viewer);
    std::thread::spawn(move || {
        let built = catch_unwind(AssertUnwindSafe(|| {
            let m = mesh::mesh_scene_with_progress(&scene, &|| {
                done.fetch_add(1, Ordering::SeqCst);
            });
            for f in &m.failures {
                eprintln!("error: {}: {f}", scene.name());
            }
            Snapshot::new(scene, m, generation, position, positions)
        }));
        let mut state = viewer.state();
        match built {
            Ok(next) => state.current = Arc::new(next),
            Err(_) => {
                state.job.error = Some(format!(
                    "meshing for generation {generation} failed (reported on the server's terminal); the previous mesh is still served"
                ));
                state.job.generation = state.current.generation;
            }
        }
        state.job.running = false;
    });
    Ok(json!({"generation": generation}))
}
