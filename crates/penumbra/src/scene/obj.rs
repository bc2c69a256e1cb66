//! Wavefront OBJ input (placeholder, being written).
