//! Harada's wall weight tables. They live in the SPH core (`rainstain_sph::wall_table`), which
//! uses them for the domain box's faces too; they are re-exported here for the wall systems.

pub use rainstain_sph::wall_table::{LATERAL, WallSample, WallTables, wall_sums};
