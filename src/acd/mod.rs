//! Approximate convex decomposition (ACD): cutting a solid at its most concave feature, again and
//! again, into nearly convex components joined by openings (paper §3; Lien & Amato, "Approximate
//! convex decomposition of polyhedra", CAGD 2008).

pub mod component;
pub mod cut;
pub mod section;

pub use component::Component;
pub use section::{Plane, Section};
pub mod measure;
pub mod opening;
mod pieces;
pub mod plane_search;
pub mod tree;

pub use opening::Opening;
pub use tree::{acd, AcdOptions, Cut, Decomposition, Part};
