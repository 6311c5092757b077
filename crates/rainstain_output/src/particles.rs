//! Particle frames for researchers: binary PLY with the frame's time and per particle its
//! position, velocity, density and id.
//!
//! Header comments `time_s <t>` and `step <n>` give the frame's simulated time and step.
//! Vertex properties: `float x y z` (metres), `float vx vy vz` (m/s), `float density` (kg/m³),
//! `uint id` and `uint generation`: the particle's entity index and generation, which together
//! name one particle for its whole life (an index is reused only after its particle is gone,
//! with a higher generation). Rows are in the solver's cell order, not by id.

use std::io::Write;
use std::path::Path;

use glam::Vec3;

use crate::OutputError;
use crate::atomic::{atomic_write, io_at};

/// One particle frame (see the module docs); every slice has one entry per particle.
#[derive(Clone, Copy, Debug)]
pub struct ParticleFrame<'a> {
    /// Simulated time, seconds.
    pub time_s: f64,
    /// Simulation step.
    pub step: u64,
    /// Positions, metres.
    pub positions: &'a [Vec3],
    /// Velocities, m/s.
    pub velocities: &'a [Vec3],
    /// Densities, kg/m³.
    pub densities: &'a [f32],
    /// (entity index, generation) per particle.
    pub ids: &'a [(u32, u32)],
}

/// Writes `frame` as binary little-endian PLY, atomically.
pub fn write_particle_frame_ply(path: &Path, frame: &ParticleFrame<'_>) -> Result<(), OutputError> {
    let n = frame.positions.len();
    if frame.velocities.len() != n || frame.densities.len() != n || frame.ids.len() != n {
        return Err(OutputError::BadInput {
            path: path.to_path_buf(),
            reason: format!("particle arrays of different lengths ({n} positions)"),
        });
    }
    let mut header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment written by rainstain_output\ncomment time_s {}\ncomment step {}\nelement vertex {n}\n",
        frame.time_s, frame.step
    );
    for p in ["x", "y", "z", "vx", "vy", "vz", "density"] {
        header += &format!("property float {p}\n");
    }
    header += "property uint id\nproperty uint generation\nend_header\n";
    let mut body = Vec::with_capacity(n * 36);
    for i in 0..n {
        for v in frame.positions[i]
            .to_array()
            .into_iter()
            .chain(frame.velocities[i].to_array())
        {
            body.extend_from_slice(&v.to_le_bytes());
        }
        body.extend_from_slice(&frame.densities[i].to_le_bytes());
        body.extend_from_slice(&frame.ids[i].0.to_le_bytes());
        body.extend_from_slice(&frame.ids[i].1.to_le_bytes());
    }
    atomic_write(path, |w| {
        let io = io_at(path);
        w.write_all(header.as_bytes()).map_err(&io)?;
        w.write_all(&body).map_err(&io)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_records() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.ply");
        let frame = ParticleFrame {
            time_s: 0.25,
            step: 12,
            positions: &[Vec3::new(1.0, 2.0, 3.0), Vec3::ZERO],
            velocities: &[Vec3::new(0.0, -4.0, 0.0), Vec3::X],
            densities: &[1000.0, 998.5],
            ids: &[(7, 1), (3, 2)],
        };
        write_particle_frame_ply(&p, &frame).unwrap();
        let b = std::fs::read(&p).unwrap();
        let end = b.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        let text = std::str::from_utf8(&b[..end]).unwrap();
        assert!(text.contains("comment time_s 0.25\ncomment step 12\nelement vertex 2\n"));
        assert_eq!(b.len() - end, 2 * 36);
        let f = |o: usize| f32::from_le_bytes(b[end + o..end + o + 4].try_into().unwrap());
        assert_eq!(f(16), -4.0);
        assert_eq!(f(24), 1000.0);
        assert_eq!(
            u32::from_le_bytes(b[end + 28..end + 32].try_into().unwrap()),
            7
        );
    }
}
