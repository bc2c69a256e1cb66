//! The viewer's HTTP server: a few worker threads on one `tiny_http`
//! listener (127.0.0.1 only), routing each request to a page asset or to an
//! endpoint of [`super::api`], and re-meshing in the background when the
//! light moves.
//!
//! A request never takes the server down: malformed input gets a 4xx with a
//! JSON message, and a panic inside a handler is caught and answered with a
//! 500, the workers serving on.

use std::io::Read;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, RwLock};
use std::time::Duration;

use anyhow::{bail, Result};
use penumbra::mesh;
use serde_json::{json, Value};
use tiny_http::{Header, Method, Request, Response, Server};

use super::api::{self, ApiError, Snapshot};
use super::assets;
use crate::scene_arg::SceneSource;

/// Largest request body accepted (a light or a query is a few hundred bytes).
const MAX_BODY: u64 = 1 << 20;
/// Most of an oversized body read (and dropped) before answering it.
const DRAIN: u64 = 64 << 20;
/// Worker threads answering requests (re-meshing runs on its own thread).
const WORKERS: usize = 4;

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
}

/// The viewer's state, shared by the workers.
pub struct Viewer {
    source: SceneSource,
    current: RwLock<Arc<Snapshot>>,
    job: Mutex<Job>,
}

impl Viewer {
    /// A viewer serving `first`, relighting `source` on request.
    pub fn new(source: SceneSource, first: Snapshot) -> Arc<Viewer> {
        let generation = first.generation;
        Arc::new(Viewer {
            source,
            current: RwLock::new(Arc::new(first)),
            job: Mutex::new(Job {
                generation,
                ..Job::default()
            }),
        })
    }

    fn snapshot(&self) -> Arc<Snapshot> {
        Arc::clone(&self.current.read().unwrap_or_else(|e| e.into_inner()))
    }

    fn job(&self) -> std::sync::MutexGuard<'_, Job> {
        self.job.lock().unwrap_or_else(|e| e.into_inner())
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

/// Serve until `stop` is set (by Ctrl-C), then return.
pub fn serve(server: Server, viewer: Arc<Viewer>, stop: Arc<AtomicBool>) {
    let server = Arc::new(server);
    let workers: Vec<_> = (0..WORKERS)
        .map(|_| {
            let (server, viewer, stop) = (server.clone(), viewer.clone(), stop.clone());
            std::thread::spawn(move || {
                while !stop.load(Ordering::SeqCst) {
                    match server.recv_timeout(Duration::from_millis(200)) {
                        Ok(Some(request)) => answer(&viewer, request),
                        Ok(None) => {}
                        Err(e) => eprintln!("warning: view: receiving a request: {e}"),
                    }
                }
            })
        })
        .collect();
    for w in workers {
        let _ = w.join();
    }
}

/// What a request is answered with.
struct Reply {
    status: u16,
    content_type: &'static str,
    body: Vec<u8>,
}

impl Reply {
    fn json(status: u16, v: &Value) -> Reply {
        Reply {
            status,
            content_type: "application/json",
            body: serde_json::to_vec(v).expect("JSON of plain values"),
        }
    }
    fn error(e: &ApiError) -> Reply {
        Reply::json(e.status, &json!({"error": e.message}))
    }
}

fn answer(viewer: &Arc<Viewer>, mut request: Request) {
    let method = request.method().clone();
    let path = request.url().split('?').next().unwrap_or("").to_string();
    let mut bytes = Vec::new();
    let reader = request.as_reader();
    let read = reader.take(MAX_BODY + 1).read_to_end(&mut bytes);
    // Drain (a bounded amount of) what is left of an oversized body, so the
    // client reads our 413 rather than a reset connection.
    let _ = std::io::copy(&mut reader.take(DRAIN), &mut std::io::sink());
    let reply = if read.is_err() {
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
    let header = Header::from_bytes(&b"Content-Type"[..], reply.content_type.as_bytes())
        .expect("static header");
    let response = Response::from_data(reply.body)
        .with_status_code(reply.status)
        .with_header(header)
        .with_header(
            Header::from_bytes(&b"Cache-Control"[..], &b"no-store"[..]).expect("static header"),
        );
    if let Err(e) = request.respond(response) {
        eprintln!("warning: view: answering {method} {path}: {e}");
    }
}

fn route(viewer: &Arc<Viewer>, method: &Method, path: &str, bytes: &[u8]) -> Reply {
    if let Some(asset) = assets::find(path) {
        return match method {
            Method::Get | Method::Head => Reply {
                status: 200,
                content_type: asset.content_type,
                body: asset.bytes.to_vec(),
            },
            _ => not_allowed(method, path, "GET"),
        };
    }
    let s = viewer.snapshot();
    let result = match (method, path) {
        (Method::Get, "/api/scene") => Ok(api::scene_json(&s)),
        (Method::Get, "/api/mesh") => {
            return Reply {
                status: 200,
                content_type: "application/json",
                body: s.mesh_body.clone(),
            }
        }
        (Method::Get, "/api/status") => Ok(status(viewer, &s)),
        (Method::Post, "/api/point") => api::point(&s, bytes),
        (Method::Post, "/api/line") => api::line(&s, bytes),
        (Method::Post, "/api/light") => relight(viewer, &s, bytes),
        (_, "/api/scene" | "/api/mesh" | "/api/status") => {
            return not_allowed(method, path, "GET")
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

fn not_allowed(method: &Method, path: &str, allowed: &str) -> Reply {
    Reply::error(&ApiError {
        status: 405,
        message: format!("{method} {path}: use {allowed}"),
    })
}

/// `GET /api/status`: the generation served, and the re-mesh under way if any.
fn status(viewer: &Viewer, s: &Snapshot) -> Value {
    let job = viewer.job();
    json!({
        "generation": s.generation,
        "meshing": job.running,
        "target_generation": job.generation,
        "done": job.done.load(Ordering::SeqCst),
        "total": job.total,
    })
}

/// `POST /api/light`: check the new light, then mesh the relit scene on a
/// thread of its own; the old mesh is served until the new one is ready.
fn relight(viewer: &Arc<Viewer>, s: &Snapshot, bytes: &[u8]) -> Result<Value, ApiError> {
    let relit = api::relight(s, &viewer.source, bytes)?;
    let mut job = viewer.job();
    if job.running {
        return Err(ApiError {
            status: 409,
            message: "a mesh is being built already; poll /api/status until it is done".into(),
        });
    }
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
    job.running = true;
    job.generation += 1;
    job.done = Arc::new(AtomicU64::new(0));
    job.total = scene.polygons().len() as u64;
    let (generation, done) = (job.generation, job.done.clone());
    let (position, positions) = (relit.position, s.light_positions);
    drop(job);
    let viewer = Arc::clone(viewer);
    std::thread::spawn(move || {
        let m = mesh::mesh_scene_with_progress(&scene, &|| {
            done.fetch_add(1, Ordering::SeqCst);
        });
        for f in &m.failures {
            eprintln!("error: {}: {f}", scene.name());
        }
        let next = Snapshot::new(scene, m, generation, position, positions);
        *viewer.current.write().unwrap_or_else(|e| e.into_inner()) = Arc::new(next);
        viewer.job().running = false;
    });
    Ok(json!({"generation": generation}))
}
