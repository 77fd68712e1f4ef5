//! Output writers: VTU snapshots with a PVD collection (ParaView), CSV time series, and
//! checkpoints. Every file is written atomically (temporary file, then rename), so a run
//! killed at any moment leaves only complete files.

pub mod atomic;
pub mod checkpoint;
pub mod csv;
pub mod vtu;
