//! The statements of an OBJ file, read one logical line at a time into
//! positions, faces and materials.

use std::collections::HashMap;

use glam::DVec3;

use super::lex::number;
use super::mtl::{parse_mtl, Material};
use crate::geometry::MAX_COORDINATE;

/// One `f` statement.
pub(super) struct Face {
    /// OBJ line of the statement.
    pub line: usize,
    /// 0-based vertex indices (positive OBJ indices are range-checked at the end).
    pub vertices: Vec<usize>,
    /// Index into the list of `usemtl` statements.
    material: Option<usize>,
    /// `"<group or object name> face <k>"`, when a name is active.
    pub name: Option<String>,
    /// Object id (`o` statements), if any.
    pub object: Option<u32>,
}

/// The state of reading an OBJ file: what its statements defined so far.
#[derive(Default)]
pub(super) struct Reader {
    /// Vertex positions (`v`).
    pub positions: Vec<DVec3>,
    texcoords: usize,
    normals: usize,
    /// Faces (`f`).
    pub faces: Vec<Face>,
    /// Positive vertex indices, checked once all vertices are known: (line, 1-based index).
    forward: Vec<(usize, i64)>,
    materials: HashMap<String, Material>,
    libraries: usize,
    /// Material names of the `usemtl` statements, with their lines.
    uses: Vec<(String, usize)>,
    current_material: Option<usize>,
    object_name: Option<String>,
    group_name: Option<String>,
    object: Option<u32>,
    next_object: u32,
    face_counts: HashMap<String, usize>,
}

impl Reader {
    /// Read one statement; `Err(message)` names what is wrong on its line.
    pub fn statement(
        &mut self,
        line: usize,
        keyword: &str,
        args: &[&str],
        mtl: &dyn Fn(&str) -> Result<String, String>,
    ) -> Result<(), String> {
        match keyword {
            "v" => self.positions.push(vertex(args)?),
            "vt" => self.texcoords += 1,
            "vn" => self.normals += 1,
            "f" => self.face(line, args)?,
            "o" => {
                self.object = Some(self.next_object);
                self.next_object += 1;
                self.object_name = (!args.is_empty()).then(|| args.join(" "));
                self.group_name = None;
            }
            "g" => self.group_name = (!args.is_empty()).then(|| args.join(" ")),
            "usemtl" => {
                if args.is_empty() {
                    return Err("usemtl needs a material name".into());
                }
                self.uses.push((args.join(" "), line));
                self.current_material = Some(self.uses.len() - 1);
            }
            "mtllib" => self.mtllib(args, mtl)?,
            _ => {}
        }
        Ok(())
    }

    /// An `f` statement: vertex references `v`, `v/vt`, `v//vn`, `v/vt/vn`.
    fn face(&mut self, line: usize, args: &[&str]) -> Result<(), String> {
        if args.len() < 3 {
            return Err(format!(
                "face has {} vertices; at least 3 are needed",
                args.len()
            ));
        }
        let mut vertices = Vec::with_capacity(args.len());
        for reference in args {
            let pieces: Vec<&str> = reference.split('/').collect();
            if pieces.len() > 3 {
                return Err(format!("face vertex '{reference}' has more than v/vt/vn"));
            }
            let v = index(pieces[0], reference, "vertex")?;
            for (piece, what, count) in [
                (pieces.get(1), "texture coordinate", self.texcoords),
                (pieces.get(2), "normal", self.normals),
            ] {
                if let Some(piece) = piece.filter(|p| !p.is_empty()) {
                    let i = index(piece, reference, what)?;
                    if i < 0 && i.unsigned_abs() as usize > count {
                        return Err(format!(
                            "face vertex '{reference}' refers to {what} {i} (relative) \
                             but only {count} are defined before this line"
                        ));
                    }
                }
            }
            vertices.push(if v < 0 {
                relative(v, self.positions.len())?
            } else {
                self.forward.push((line, v));
                (v - 1) as usize
            });
        }
        let name = self
            .group_name
            .as_ref()
            .or(self.object_name.as_ref())
            .map(|n| {
                let k = self.face_counts.entry(n.clone()).or_insert(0);
                *k += 1;
                format!("{n} face {}", *k - 1)
            });
        self.faces.push(Face {
            line,
            vertices,
            material: self.current_material,
            name,
            object: self.object,
        });
        Ok(())
    }

    /// An `mtllib` statement: every library it names, loaded with `mtl`.
    fn mtllib(
        &mut self,
        args: &[&str],
        mtl: &dyn Fn(&str) -> Result<String, String>,
    ) -> Result<(), String> {
        if args.is_empty() {
            return Err("mtllib needs a file name".into());
        }
        for name in args {
            let text =
                mtl(name).map_err(|e| format!("cannot read material library '{name}': {e}"))?;
            let library =
                parse_mtl(&text).map_err(|e| format!("in material library '{name}': {e}"))?;
            self.materials.extend(library);
            self.libraries += 1;
        }
        Ok(())
    }

    /// The earliest error that shows only once the whole file is read: a
    /// face referring to a vertex never defined, or an unknown material.
    pub fn late_error(&self) -> Option<(usize, String)> {
        let mut late: Option<(usize, String)> = None;
        let mut note = |line: usize, message: String| {
            if late.as_ref().is_none_or(|(l, _)| line < *l) {
                late = Some((line, message));
            }
        };
        let count = self.positions.len();
        if let Some(&(line, v)) = self.forward.iter().find(|(_, v)| *v as usize > count) {
            note(
                line,
                format!("face refers to vertex {v} but only {count} are defined"),
            );
        }
        if let Some((name, line)) = self
            .uses
            .iter()
            .find(|(name, _)| !self.materials.contains_key(name))
        {
            note(*line, self.unknown_material(name));
        }
        late
    }

    fn unknown_material(&self, name: &str) -> String {
        if self.libraries == 0 {
            return format!(
                "unknown material '{name}': the OBJ loads no material library (mtllib)"
            );
        }
        let mut known: Vec<&str> = self.materials.keys().map(String::as_str).collect();
        known.sort_unstable();
        format!(
            "unknown material '{name}'; the material libraries define: {}",
            if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            }
        )
    }

    /// The material of a face (after [`Reader::late_error`] found none unknown).
    pub fn material_of(&self, face: &Face) -> Option<&Material> {
        face.material.map(|m| &self.materials[&self.uses[m].0])
    }
}

/// A `v x y z [w]` statement's position (further numbers checked and ignored).
fn vertex(args: &[&str]) -> Result<DVec3, String> {
    if args.len() < 3 {
        return Err(format!(
            "vertex needs 3 coordinates (x y z), got {}",
            args.len()
        ));
    }
    let values = args
        .iter()
        .map(|t| number(t, "vertex coordinate"))
        .collect::<Result<Vec<f64>, String>>()?;
    if let Some(k) = (0..3).find(|&k| values[k].abs() > MAX_COORDINATE) {
        return Err(format!(
            "vertex coordinate '{}' exceeds the limit |coordinate| <= {MAX_COORDINATE:e}",
            args[k]
        ));
    }
    Ok(DVec3::new(values[0], values[1], values[2]))
}

/// An OBJ index (non-zero integer), or a message naming the reference.
fn index(piece: &str, reference: &str, what: &str) -> Result<i64, String> {
    match piece.parse::<i64>() {
        Ok(0) => Err(format!(
            "face vertex '{reference}': {what} index 0 is invalid (OBJ indices start at 1)"
        )),
        Ok(i) => Ok(i),
        Err(_) => Err(format!(
            "face vertex '{reference}': {what} index '{piece}' is not an integer"
        )),
    }
}

/// Resolve a negative (relative) OBJ vertex index against the `count` vertices
/// defined so far, to a 0-based index.
fn relative(i: i64, count: usize) -> Result<usize, String> {
    let back = i.unsigned_abs() as usize;
    if back > count {
        Err(format!(
            "face refers to vertex {i} (relative) but only {count} are defined before this line"
        ))
    } else {
        Ok(count - back)
    }
}
