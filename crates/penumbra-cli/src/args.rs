//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Exact soft shadows from polygonal area lights (Drettakis & Fiume 1996).
#[derive(Parser, Debug)]
#[command(name = "penumbra", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// List the built-in scenes with their polygon, vertex and edge counts.
    Scenes {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Irradiance, its gradient and the backprojection at receiver points.
    Irradiance(IrradianceArgs),
    /// Ray-cast an image of a scene.
    Render(RenderArgs),
    /// Build the discontinuity mesh and write it: an SVG per receiver, a glTF
    /// binary with irradiance as vertex colours, the mesh as JSON, statistics.
    Mesh(MeshArgs),
    /// Build the interpolant of the mesh and write it: a glTF binary of its
    /// elements, the nodes and elements as JSON, an SVG of the triangulation
    /// per receiver, statistics.
    Interpolate(InterpolateArgs),
    /// The numerical evaluation of Sec. VII: the interpolant against the exact
    /// irradiance, in object space (Eq. 7) and image space (Eq. 8, every view),
    /// laid out like the paper's Table III, with difference images.
    Evaluate(EvaluateArgs),
    /// Size against error: sweep the mesh reduction's area tolerance and the
    /// degree selection's linear tolerance (each alone, and paired), measure
    /// every interpolant's eps_os (Eq. 7) and eps_is (Eq. 8) against the
    /// exact irradiance, and plot them against its nodes.
    Tradeoff(TradeoffArgs),
    /// The empirical study of penumbral irradiance: monotonicity along mesh
    /// edges and face diagonals (Tables I and II of the paper).
    Study(StudyArgs),
    /// Irradiance and its derivatives along segments on a receiver (Figs. 4-6, 12).
    PlotLine(PlotLineArgs),
    /// Build the discontinuity mesh and check its invariants (purity, spurious
    /// edges, coverage, exactness); exits non-zero if any fails.
    Verify(VerifyArgs),
    /// Benchmarks (medians of several runs).
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Run the fuzz harness: mutated small scenes through loading, meshing,
    /// `verify` and mesh-against-exact irradiance; exits non-zero on findings.
    Fuzz(FuzzArgs),
    /// A local web viewer: the scene coloured by exact irradiance, its
    /// discontinuity mesh, and the backprojection of any point clicked.
    View(ViewArgs),
}

/// Which scene, and its light.
#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// A built-in scene name (see `penumbra scenes`) or a .json / .obj file.
    #[arg(long)]
    pub scene: String,
    /// Built-in scenes: a light position index (default 0). Files: a light's
    /// vertices as "x,y,z;x,y,z;x,y,z;...", replacing the file's lights.
    /// Repeat for several lights (built-in: several positions at once).
    #[arg(long, allow_hyphen_values = true)]
    pub light: Vec<String>,
    /// Radiance of the lights given with --light on a file scene (default 1):
    /// once for all of them, or once per --light, in order.
    #[arg(long)]
    pub radiance: Vec<f64>,
    /// Refuse a scene file with degenerate, non-planar or out-of-range
    /// polygons instead of dropping, splitting or clamping them (with a
    /// warning).
    #[arg(long)]
    pub strict: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointMethod {
    /// From the exact from-point backprojection.
    Exact,
    /// The stratified Monte Carlo oracle (with standard error).
    Montecarlo,
    /// Through the discontinuity mesh: the face's stored backprojection, no visibility query.
    Mesh,
    /// Through the interpolant of the mesh (see --degree, --eps).
    Interpolant,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DegreeArg {
    /// Linear elements (3 nodes).
    Linear,
    /// Quadratic elements (6 nodes).
    Quadratic,
}

/// How an interpolant is built.
#[derive(Args, Debug, Clone)]
pub struct InterpolantArgs {
    /// Degree of every element (interpolants).
    #[arg(long, value_enum, default_value = "quadratic")]
    pub degree: DegreeArg,
    /// Adaptive subdivision (interpolants): split every side whose end values
    /// differ by more than this, in W/m^2, or along which irradiance is not
    /// monotonic. Off when not given.
    #[arg(long, allow_hyphen_values = true)]
    pub eps: Option<f64>,
    /// Passes of adaptive subdivision, at most.
    #[arg(long, default_value_t = 4)]
    pub max_passes: u32,
    /// Leave out the structured sampling of light faces (the lines through the
    /// unoccluded maximum and inflection points, bi-quadratic cells).
    #[arg(long)]
    pub no_structured: bool,
    /// Refine the structured sampling's lines until the bi-quadratic
    /// interpolant of the unoccluded irradiance is within this share of the
    /// receiver's unoccluded maximum on every cell (0: no refinement, the
    /// lines of the maximum and inflection points only).
    #[arg(long, default_value_t = penumbra::interpolation::STRUCTURED_TOL, allow_hyphen_values = true)]
    pub ss_tol: f64,
    /// Leave out the degenerate tensor-product elements at singular vertices
    /// (quadratic elements only).
    #[arg(long)]
    pub no_singular: bool,
    /// Mesh reduction (Sec. V-B.1): merge the faces whose area is below this
    /// share of the receiver's largest penumbral face into neighbours (the
    /// paper's Tables IV and V use 0.01 and 0.09). The exact irradiance is
    /// kept (`--method mesh` stays exact); the interpolant is built on the
    /// merged faces. Off when not given.
    #[arg(long, allow_hyphen_values = true)]
    pub area_tol: Option<f64>,
    /// Degree selection (Sec. VI-A): a triangle side along which irradiance
    /// is monotonic and whose end values differ by less than this share of
    /// the scene's largest unoccluded irradiance is linear (Tables VI and
    /// VII use 0.001 and 0.008). Off when not given.
    #[arg(long, allow_hyphen_values = true)]
    pub linear_tol: Option<f64>,
    /// A bound on the interpolant's error, in W/m^2 (absolute irradiance):
    /// every element is checked against the exact irradiance at sample
    /// points and refined until its error is at most this (a bounded build;
    /// see the README). Without --linear-tol, degree selection uses 4 times
    /// this bound. Off when not given.
    #[arg(long, allow_hyphen_values = true)]
    pub max_error: Option<f64>,
}

#[derive(Args, Debug)]
pub struct IrradianceArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The receiver point "x,y,z".
    #[arg(
        long,
        conflicts_with = "points",
        required_unless_present = "points",
        allow_hyphen_values = true
    )]
    pub at: Option<String>,
    /// The receiver normal "nx,ny,nz" (default: the normal of the polygon containing the point, turned towards the light).
    #[arg(long, conflicts_with = "points", allow_hyphen_values = true)]
    pub normal: Option<String>,
    /// A JSON batch: {"queries": [{"point": [x,y,z], "normal": [nx,ny,nz]}]} ("normal" optional).
    #[arg(long)]
    pub points: Option<PathBuf>,
    /// How irradiance is computed.
    #[arg(long, value_enum, default_value = "exact")]
    pub method: PointMethod,
    #[command(flatten)]
    pub interpolant: InterpolantArgs,
    /// Shadow rays per point for --method montecarlo.
    #[arg(long, default_value_t = 65536)]
    pub spp: usize,
    /// Seed of the Monte Carlo estimate.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// A named view of the scene (default: its first).
    #[arg(long, conflicts_with = "camera")]
    pub view: Option<String>,
    /// A JSON camera: {"eye": [..], "target": [..], "up": [..], "fov_y_deg": 45}.
    #[arg(long)]
    pub camera: Option<PathBuf>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 480)]
    pub height: u32,
    /// Sub-pixel rays per axis (anti-aliasing).
    #[arg(long, default_value_t = 1)]
    pub supersample: u32,
    /// How irradiance is computed.
    #[arg(long, value_enum, default_value = "exact")]
    pub method: PointMethod,
    #[command(flatten)]
    pub interpolant: InterpolantArgs,
    /// Shadow rays per shading point for --method montecarlo.
    #[arg(long, default_value_t = 64)]
    pub spp: usize,
    /// Radiance multiplier before sRGB encoding (default: automatic, see the README).
    #[arg(long)]
    pub exposure: Option<f64>,
    /// Output PNG file.
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// Throughput of exact from-point irradiance at penumbra points, all cores.
    Irradiance(BenchIrradianceArgs),
    /// Discontinuity mesh construction time and mesh-based irradiance throughput.
    Mesh(BenchMeshArgs),
    /// The interpolant's full pipeline (mesh, backprojections, domains,
    /// elements) and its evaluation throughput.
    Interpolate(BenchInterpolateArgs),
    /// How meshing time and peak memory grow with the size of a generated
    /// scene family: each size meshed by `bench mesh` in its own process, the
    /// growth exponent fitted on log-log axes.
    Scale(BenchScaleArgs),
}

/// Arguments of `penumbra bench scale`.
#[derive(Args, Debug)]
pub struct BenchScaleArgs {
    /// The generated family (see `penumbra scenes`): tables, clutter or sphere.
    #[arg(long, default_value = "tables")]
    pub family: String,
    /// Comma-separated sizes: the K of tables-K, the N of clutter-N or sphere-N.
    #[arg(long, default_value = "1,2,4,8")]
    pub sizes: String,
    /// Timed runs per size (medians are reported).
    #[arg(long, default_value_t = 1)]
    pub runs: usize,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Also write a log-log plot of time and peak memory against polygons (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct BenchMeshArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Number of timed runs (the median is reported).
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    /// Number of penumbra points for the mesh-based irradiance throughput.
    #[arg(long, default_value_t = 20000)]
    pub points: usize,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct BenchInterpolateArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub interpolant: InterpolantArgs,
    /// Number of timed runs (the median is reported).
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    /// Number of receiver points for the evaluation throughput.
    #[arg(long, default_value_t = 2_000_000)]
    pub points: usize,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct BenchIrradianceArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Number of penumbra points evaluated per run.
    #[arg(long, default_value_t = 20000)]
    pub points: usize,
    /// Number of timed runs (the median is reported).
    #[arg(long, default_value_t = 7)]
    pub runs: usize,
    /// Also time with the gradient.
    #[arg(long)]
    pub gradient: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct VerifyArgs {
    /// `--scene all` checks every built-in scene at every light position.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Random sample points over all receivers.
    #[arg(long, default_value_t = 20000)]
    pub samples: usize,
    /// Seed of the sample points.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct MeshArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Mesh reduction (Sec. V-B.1, Figs. 13 and 14): also draw the mesh
    /// reduced at this area tolerance (a share of the receiver's largest
    /// penumbral face, in (0, 1)) into reduced/ and reduced-detail/.
    #[arg(long, allow_hyphen_values = true)]
    pub area_tol: Option<f64>,
    /// The detail window (Figs. 13d, 14d) as x0,y0,x1,y1 in the detail
    /// receiver's frame (printed, with the frame's bounds); by default the
    /// square of a quarter of the receiver holding the most faces.
    #[arg(long, allow_hyphen_values = true)]
    pub detail: Option<String>,
    /// The receiver (polygon index) of the detail view; by default the one
    /// with the most faces.
    #[arg(long)]
    pub detail_receiver: Option<u32>,
    /// Also write a PNG beside every SVG.
    #[arg(long)]
    pub png: bool,
    /// Output directory (created if missing).
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Args, Debug)]
pub struct InterpolateArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub interpolant: InterpolantArgs,
    /// Also write a PNG beside every SVG.
    #[arg(long)]
    pub png: bool,
    /// Output directory (created if missing).
    #[arg(short, long)]
    pub output: PathBuf,
}

/// The scenes of `study` and `evaluate`: the paper's suite or one scene.
#[derive(Args, Debug)]
pub struct SuiteArgs {
    /// Run the paper's protocol on the built-in scenes, at the paper's light
    /// positions (study: Tables I and II; evaluate: Tables III-VIII).
    #[arg(long, value_parser = ["paper"], conflicts_with = "scene")]
    pub suite: Option<String>,
    /// One scene instead (built-in name or file).
    #[arg(long)]
    pub scene: Option<String>,
    /// Light position index (built-in) or vertices (files).
    #[arg(long, allow_hyphen_values = true)]
    pub light: Option<String>,
    /// Radiance of a light given with --light on a file scene.
    #[arg(long)]
    pub radiance: Option<f64>,
}

#[derive(Args, Debug)]
pub struct EvaluateArgs {
    #[command(flatten)]
    pub runs: SuiteArgs,
    #[command(flatten)]
    pub interpolant: InterpolantArgs,
    /// Width of the images in pixels.
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    /// Height of the images in pixels.
    #[arg(long, default_value_t = 480)]
    pub height: u32,
    /// Sample points per face for eps_os (Eq. 7).
    #[arg(long, default_value_t = 16)]
    pub points: usize,
    /// With --suite: also write every render and difference image (a single
    /// scene always writes them).
    #[arg(long)]
    pub images: bool,
    /// Directory for table3.md, table3.csv, evaluation.json and images/.
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Args, Debug)]
pub struct TradeoffArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Comma-separated area tolerances swept alone (mesh reduction, Sec.
    /// V-B.1: shares of each receiver's largest penumbral face, in (0, 1)).
    #[arg(
        long,
        default_value = "0.005,0.01,0.03,0.09,0.2",
        allow_hyphen_values = true
    )]
    pub area_tols: String,
    /// Comma-separated linear tolerances swept alone (degree selection, Sec.
    /// VI-A: shares of the scene's largest unoccluded irradiance).
    #[arg(
        long,
        default_value = "0.0005,0.001,0.002,0.008,0.02,0.05",
        allow_hyphen_values = true
    )]
    pub linear_tols: String,
    /// Comma-separated AREA:LINEAR pairs applied together ("" for none).
    #[arg(
        long,
        default_value = "0.01:0.001,0.09:0.008",
        allow_hyphen_values = true
    )]
    pub combined: String,
    /// Width of the images of eps_is in pixels.
    #[arg(long, default_value_t = 320)]
    pub width: u32,
    /// Height of the images of eps_is in pixels.
    #[arg(long, default_value_t = 240)]
    pub height: u32,
    /// Sample points per face for eps_os (Eq. 7).
    #[arg(long, default_value_t = 16)]
    pub points: usize,
    /// Directory for tradeoff.json, tradeoff.csv, tradeoff.svg and tradeoff.png.
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Args, Debug)]
pub struct StudyArgs {
    #[command(flatten)]
    pub runs: SuiteArgs,
    /// Directory for table1.md, table1.csv, table2.md, table2.csv.
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Args, Debug)]
pub struct PlotLineArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Start "x,y,z" of a segment on a receiver (repeat with --to for several segments).
    #[arg(long, required = true, allow_hyphen_values = true)]
    pub from: Vec<String>,
    /// End "x,y,z" of a segment (one per --from).
    #[arg(long, required = true, allow_hyphen_values = true)]
    pub to: Vec<String>,
    /// Samples along each segment.
    #[arg(long, default_value_t = 400)]
    pub samples: usize,
    /// Where along the first segment (0..1) the backprojection is drawn on the render.
    #[arg(long, default_value_t = 0.5)]
    pub at_t: f64,
    /// Plot file (.png or .svg).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also a ray-cast render (PNG) with the segments drawn on the receiver and
    /// the backprojection instance drawn on the light.
    #[arg(long)]
    pub render: Option<PathBuf>,
    /// View of the render.
    #[arg(long)]
    pub view: Option<String>,
}

#[derive(Args, Debug)]
pub struct ViewArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Port on 127.0.0.1 to serve on (0: any free port; the URL is printed).
    #[arg(long, default_value_t = 7878)]
    pub port: u16,
    /// Open the page in the default browser once the server is up.
    #[arg(long)]
    pub open: bool,
}

#[derive(Args, Debug)]
pub struct FuzzArgs {
    /// Run for this many seconds (a case under way is finished).
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Run this many cases (default 1000 when --seconds is not given).
    #[arg(long)]
    pub cases: Option<u64>,
    /// Seed of the run: case k has seed `seed * 2^32 + k`.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Directory for the findings, `<kind>-<seed>.json` each, and `findings.json` (created if missing).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A case taking longer than this many seconds is a `slow` finding.
    #[arg(long, default_value_t = 60.0)]
    pub time_limit: f64,
    /// Points sampled by `verify` in each case.
    #[arg(long, default_value_t = 1000)]
    pub samples: usize,
    /// Stop after this many slow cases (each keeps running in the background).
    #[arg(long, default_value_t = 4)]
    pub max_slow: u64,
    /// Instead of fuzzing, print the smallest scene (fewest polygons, then
    /// vertices) that fails like this finding's scene file.
    #[arg(long, conflicts_with_all = ["seconds", "cases", "out", "check"])]
    pub minimise: Option<PathBuf>,
    /// Instead of fuzzing, run the checker on these scene files and print each
    /// outcome (clean error, passed, or the finding); non-zero exit on findings.
    #[arg(long, num_args = 1.., conflicts_with_all = ["seconds", "cases", "out"])]
    pub check: Vec<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}
