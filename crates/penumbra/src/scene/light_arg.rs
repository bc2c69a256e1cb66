//! A light given on the command line, as `"x,y,z;x,y,z;x,y,z;..."`.

use glam::DVec3;

use super::Light;

/// Parse a light given on the command line as `"x,y,z;x,y,z;x,y,z;..."`
/// (whitespace around numbers and separators is allowed, as is a trailing `;`).
///
/// The vertices must be counter-clockwise seen from the lit side; shape checks
/// (planarity, convexity) are left to scene validation.
///
/// ```
/// let light = penumbra::scene::parse_light_arg("0,2,0; 1,2,0; 1,2,1", 5.0).unwrap();
/// assert_eq!(light.vertices.len(), 3);
/// assert_eq!(light.radiance, 5.0);
/// assert!(penumbra::scene::parse_light_arg("0,2,0;1,2", 5.0).is_err());
/// ```
pub fn parse_light_arg(spec: &str, radiance: f64) -> Result<Light, String> {
    let mut pieces: Vec<&str> = spec.split(';').map(str::trim).collect();
    if pieces.last() == Some(&"") {
        pieces.pop();
    }
    if pieces.iter().all(|p| p.is_empty()) {
        return Err("the light is empty; expected vertices as \"x,y,z;x,y,z;x,y,z;...\"".into());
    }
    let count = pieces.len();
    let mut vertices = Vec::with_capacity(count);
    for (k, piece) in pieces.iter().enumerate() {
        let which = format!("light vertex {} of {count} (\"{piece}\")", k + 1);
        let coordinates: Vec<&str> = piece.split(',').map(str::trim).collect();
        if coordinates.len() != 3 {
            return Err(format!(
                "{which} has {} coordinates; expected 3 as x,y,z",
                if piece.is_empty() {
                    0
                } else {
                    coordinates.len()
                }
            ));
        }
        let mut xyz = [0.0; 3];
        for (axis, (c, name)) in coordinates.iter().zip(["x", "y", "z"]).enumerate() {
            xyz[axis] = match c.parse::<f64>() {
                Ok(x) if x.is_finite() => x,
                _ => {
                    return Err(format!(
                        "{which}: {name} coordinate '{c}' is not a finite number"
                    ))
                }
            };
        }
        vertices.push(DVec3::from(xyz));
    }
    if vertices.len() < 3 {
        return Err(format!(
            "the light has {} vertices; at least 3 are needed (\"x,y,z;x,y,z;x,y,z;...\")",
            vertices.len()
        ));
    }
    Ok(Light::new(vertices, radiance))
}
