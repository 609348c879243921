//! Editing geometry shared by the data generator, the field engine and scenes: parametric
//! splines (paper §III-D) and the vector-field deformation (paper §III-D).

pub mod field;
pub mod spline;
