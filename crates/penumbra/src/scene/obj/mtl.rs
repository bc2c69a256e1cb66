//! MTL material libraries: `newmtl`, `Kd` and `Ke`.

use super::lex::{logical_lines, number};
use crate::scene::Rgb;

/// A material of an MTL library.
#[derive(Clone, Debug, Default)]
pub(super) struct Material {
    /// Diffuse reflectance, if given.
    pub kd: Option<Rgb>,
    /// Emitted radiance (zero: not an emitter).
    pub ke: Rgb,
}

/// Parse a colour statement's arguments: `r` or `r g b`.
fn colour(args: &[&str], keyword: &str) -> Result<Rgb, String> {
    if matches!(args.first(), Some(&"spectral") | Some(&"xyz")) {
        return Err(format!(
            "{keyword} {} colours are not supported; give r g b",
            args[0]
        ));
    }
    let what = format!("{keyword} component");
    match args {
        [r] => {
            let r = number(r, &what)?;
            Ok([r; 3])
        }
        [r, g, b] => Ok([number(r, &what)?, number(g, &what)?, number(b, &what)?]),
        _ => Err(format!(
            "{keyword} needs 3 numbers (r g b), got {}",
            args.len()
        )),
    }
}

/// Parse an MTL library; errors are `"line N: ..."` within the library.
pub(super) fn parse_mtl(text: &str) -> Result<Vec<(String, Material)>, String> {
    let mut materials: Vec<(String, Material)> = Vec::new();
    for (line, content) in logical_lines(text) {
        let mut tokens = content.split_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        let args: Vec<&str> = tokens.collect();
        let at = |message: String| format!("line {line}: {message}");
        match keyword {
            "newmtl" => {
                if args.is_empty() {
                    return Err(at("newmtl needs a material name".into()));
                }
                materials.push((args.join(" "), Material::default()));
            }
            "Kd" | "Ke" => {
                let value = colour(&args, keyword).map_err(at)?;
                let Some((_, material)) = materials.last_mut() else {
                    return Err(at(format!("{keyword} before any newmtl")));
                };
                if keyword == "Kd" {
                    material.kd = Some(value);
                } else {
                    material.ke = value;
                }
            }
            _ => {}
        }
    }
    Ok(materials)
}
