pub mod campbell;
