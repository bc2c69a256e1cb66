use penumbra::backprojection::from_point;
use penumbra::mesh;
use penumbra::scene::builtin;
use rand::SeedableRng;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = builtin::load(&args[1], args.get(2).map_or(0, |s| s.parse().unwrap())).unwrap();
    if let Some(e) = args.get(3) {
        let e: u32 = e.parse().unwrap();
        let t = scene.topology();
        let [a, b] = t.edge(e);
        println!(
            "edge {e}: {:?} -> {:?}, polygons {:?}",
            t.vertex(a),
            t.vertex(b),
            t.edge_polygons(e)
                .iter()
                .map(|&p| scene.polygon_label(p as usize))
                .collect::<Vec<_>>()
        );
        println!("light {:?}", scene.light().vertices);
        return;
    }
    if let Some(r) = std::env::var("RECV").ok() {
        let r: u32 = r.parse().unwrap();
        let rec = penumbra::events::Receiver::new(&scene, r);
        let (traces, counts) = penumbra::events::source_traces(&scene, &rec);
        println!(
            "{counts:?} source {:?}",
            rec.source.as_ref().map(|s| (&s.kinds, &s.vertices))
        );
        let merge = 1e-9 * scene.tolerance().diameter;
        let lo = rec
            .local
            .iter()
            .fold(glam::DVec2::INFINITY, |a, &p| a.min(p));
        let hi = rec
            .local
            .iter()
            .fold(glam::DVec2::NEG_INFINITY, |a, &p| a.max(p));
        let segs: Vec<_> = traces
            .iter()
            .filter_map(|t| {
                penumbra::mesh::clip_to_box(t.a, t.b, lo, hi)
                    .map(|(a, b)| penumbra::arrangement::Segment { a, b, tag: t.event })
            })
            .collect();
        for s in segs
            .iter()
            .filter(|s| format!("{:?}", s.tag).contains("source_vertex: 1, edge: 26 "))
        {
            println!("clipped {:?}", s);
        }
        let arr = penumbra::arrangement::Arrangement::build(segs, merge);
        for e in arr.edges.iter().filter(|e| {
            e.tags
                .iter()
                .any(|t| format!("{:?}", t).contains("source_vertex: 1, edge: 26 "))
        }) {
            println!(
                "arr edge {:?} {:?} faces {:?}",
                arr.nodes[e.nodes[0] as usize], arr.nodes[e.nodes[1] as usize], e.faces
            );
        }
        for t in traces.iter().filter(|t| {
            format!("{:?}", t.event).contains(&std::env::var("PAT").unwrap_or_default())
        }) {
            println!("{:?}", t);
        }
        return;
    }
    let m = mesh::mesh_scene(&scene);
    for (i, rm) in m.receivers.iter().enumerate() {
        let c = rm.faces.iter().map(|f| f.area).sum::<f64>() / scene.geometry(i).area;
        if (c - 1.0).abs() > 1e-12 {
            println!("coverage {} {}: {c}", i, scene.polygon_label(i));
        }
    }
    let sampler = penumbra::scene::SurfaceSampler::new(&scene);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    let mut shown = 0;
    for _ in 0..20000 {
        let (id, p) = sampler.sample(&mut rng);
        let rm = &m.receivers[id as usize];
        let l = rm.receiver.frame.to_local(p);
        let Some(f) = rm.locate(l) else {
            println!("unlocated {id}");
            continue;
        };
        let inst = from_point(&scene, &rm.receiver.query(l));
        if inst.structure() != rm.faces[f].structure && shown < 5 && std::env::var("WALK").is_ok() {
            let a = rm.faces[f].sample;
            let mut prev = from_point(&scene, &rm.receiver.query(a)).structure();
            for k in 1..=200 {
                let t = k as f64 / 200.0;
                let x = a + (l - a) * t;
                let st = from_point(&scene, &rm.receiver.query(x)).structure();
                if st != prev {
                    println!(
                        "  transition near local {:?} world {:?}: {:?}",
                        x,
                        rm.receiver.frame.to_world(x),
                        st.iter()
                            .map(|l| l
                                .iter()
                                .map(|x| x.to_string())
                                .collect::<Vec<_>>()
                                .join(" "))
                            .collect::<Vec<_>>()
                    );
                    prev = st;
                }
            }
            println!(
                "  sample {:?} point local {:?}; face outer {:?}",
                a, l, rm.faces[f].outer
            );
        }
        if inst.structure() != rm.faces[f].structure && shown < 5 {
            shown += 1;
            println!(
                "impure at {} {:?}: point {:?}\n  face {:?}\n  point {:?}",
                id,
                scene.polygon_label(id as usize),
                p,
                rm.faces[f]
                    .structure
                    .iter()
                    .map(|l| l
                        .iter()
                        .map(|x| x.to_string())
                        .collect::<Vec<_>>()
                        .join(" "))
                    .collect::<Vec<_>>(),
                inst.structure()
                    .iter()
                    .map(|l| l
                        .iter()
                        .map(|x| x.to_string())
                        .collect::<Vec<_>>()
                        .join(" "))
                    .collect::<Vec<_>>()
            );
        }
    }
}
#[allow(dead_code)]
fn dummy() {}
