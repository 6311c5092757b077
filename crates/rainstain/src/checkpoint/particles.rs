//! `particles.bin`: every fluid particle's state, in query iteration order, bit-exact.
//!
//! Layout (all little-endian): the 8-byte magic `RSTNPRT1`, the record count (u64), the record
//! size in bytes (u32, [`RECORD_BYTES`]), then one record per particle:
//!
//! | field | type |
//! | --- | --- |
//! | position, m | 3 × f32 |
//! | velocity, m/s | 3 × f32 |
//! | density, kg/m³ | f32 |
//! | pressure, Pa | f32 |
//! | acceleration, m/s² | 3 × f32 |
//! | carried dirt, kg per kind | [`MAX_DIRT_KINDS`] × f64 |
//! | in contact | u8 (0 or 1) |
//! | last wall touched: wall index, `u32::MAX` = none | u32 |
//! | last surface point, m | 3 × f32 |
//! | last contact time, contact time, resting time, s | 3 × f64 |
//!
//! The wall index is the wall's position among the app's `Wall` entities sorted by entity;
//! `build_app` spawns the walls first, so a rebuilt app gives them the same entities and the
//! index names the same wall.

use std::io::Write;
use std::path::Path;

use glam::Vec3;
use rainstain_dirt::MAX_DIRT_KINDS;

use super::CheckpointError;

/// The file's first eight bytes.
pub const MAGIC: &[u8; 8] = b"RSTNPRT1";
/// Bytes per particle record.
pub const RECORD_BYTES: usize = 4 * 3 * 3 + 4 * 2 + 8 * MAX_DIRT_KINDS + 1 + 4 + 4 * 3 + 8 * 3;
const HEADER_BYTES: usize = 8 + 8 + 4;

/// One particle's saved state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ParticleRecord {
    /// Position, metres.
    pub position: Vec3,
    /// Velocity, m/s.
    pub velocity: Vec3,
    /// Density of the last step, kg/m³.
    pub density: f32,
    /// Pressure of the last step, Pa.
    pub pressure: f32,
    /// Acceleration of the last step, m/s².
    pub acceleration: Vec3,
    /// Carried dirt, kg per kind.
    pub carried_kg: [f64; MAX_DIRT_KINDS],
    /// Touching a wall at the end of the last step.
    pub in_contact: bool,
    /// Index of the wall touched last (see the module docs).
    pub wall: Option<u32>,
    /// Surface point of the last contact, metres.
    pub last_surface_point: Vec3,
    /// Simulated time of the last contact, s.
    pub last_contact_time_s: f64,
    /// Total contact time, s.
    pub contact_time_s: f64,
    /// Unbroken resting time, s.
    pub resting_time_s: f64,
}

fn put_vec3(out: &mut Vec<u8>, v: Vec3) {
    for x in v.to_array() {
        out.extend_from_slice(&x.to_le_bytes());
    }
}

/// Encodes the records (header included).
pub fn encode(records: &[ParticleRecord]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_BYTES + records.len() * RECORD_BYTES);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(records.len() as u64).to_le_bytes());
    out.extend_from_slice(&(RECORD_BYTES as u32).to_le_bytes());
    for r in records {
        put_vec3(&mut out, r.position);
        put_vec3(&mut out, r.velocity);
        out.extend_from_slice(&r.density.to_le_bytes());
        out.extend_from_slice(&r.pressure.to_le_bytes());
        put_vec3(&mut out, r.acceleration);
        for kg in r.carried_kg {
            out.extend_from_slice(&kg.to_le_bytes());
        }
        out.push(r.in_contact as u8);
        out.extend_from_slice(&r.wall.unwrap_or(u32::MAX).to_le_bytes());
        put_vec3(&mut out, r.last_surface_point);
        for t in [r.last_contact_time_s, r.contact_time_s, r.resting_time_s] {
            out.extend_from_slice(&t.to_le_bytes());
        }
    }
    out
}

/// Writes the records to `path` atomically.
pub fn write(path: &Path, records: &[ParticleRecord]) -> Result<(), CheckpointError> {
    rainstain_output::atomic_write(path, |w| {
        w.write_all(&encode(records))
            .map_err(|source| rainstain_output::OutputError::Io {
                path: path.to_path_buf(),
                source,
            })
    })?;
    Ok(())
}

/// A little cursor over the record bytes (the length was checked up front).
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let b: [u8; N] = self.bytes[self.at..self.at + N]
            .try_into()
            .expect("length checked");
        self.at += N;
        b
    }
    fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.take())
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn vec3(&mut self) -> Vec3 {
        Vec3::new(self.f32(), self.f32(), self.f32())
    }
}

/// Decodes `bytes` (read from `path`, named in errors); `walls` is the number of walls, which
/// every wall index must stay below.
pub fn decode(
    path: &Path,
    bytes: &[u8],
    walls: usize,
) -> Result<Vec<ParticleRecord>, CheckpointError> {
    let corrupt = |reason: String| CheckpointError::Corrupt {
        path: path.to_path_buf(),
        reason,
    };
    if bytes.len() < HEADER_BYTES || &bytes[..8] != MAGIC {
        return Err(corrupt(format!(
            "not a particle file (expected it to start with {:?})",
            std::str::from_utf8(MAGIC).unwrap_or_default()
        )));
    }
    let count = u64::from_le_bytes(bytes[8..16].try_into().expect("8 bytes"));
    let size = u32::from_le_bytes(bytes[16..20].try_into().expect("4 bytes")) as usize;
    if size != RECORD_BYTES {
        return Err(corrupt(format!(
            "records of {size} bytes; this build reads {RECORD_BYTES}"
        )));
    }
    let expected = (count as u128) * (RECORD_BYTES as u128) + HEADER_BYTES as u128;
    if bytes.len() as u128 != expected {
        return Err(corrupt(format!(
            "{} bytes, but {count} particles need {expected} (truncated?)",
            bytes.len()
        )));
    }
    let mut r = Reader {
        bytes,
        at: HEADER_BYTES,
    };
    let mut out = Vec::with_capacity(count as usize);
    for i in 0..count {
        let position = r.vec3();
        let velocity = r.vec3();
        let density = r.f32();
        let pressure = r.f32();
        let acceleration = r.vec3();
        let mut carried_kg = [0.0; MAX_DIRT_KINDS];
        for kg in &mut carried_kg {
            *kg = r.f64();
        }
        let in_contact = match r.take::<1>()[0] {
            0 => false,
            1 => true,
            b => {
                return Err(corrupt(format!(
                    "particle {i}: contact flag {b} is not 0 or 1"
                )));
            }
        };
        let wall = match r.u32() {
            u32::MAX => None,
            w if (w as usize) < walls => Some(w),
            w => {
                return Err(corrupt(format!(
                    "particle {i}: wall index {w}, but the scene has {walls} wall(s)"
                )));
            }
        };
        let last_surface_point = r.vec3();
        let (last_contact_time_s, contact_time_s, resting_time_s) = (r.f64(), r.f64(), r.f64());
        if !(position.is_finite() && velocity.is_finite()) {
            return Err(corrupt(format!(
                "particle {i}: position {position} or velocity {velocity} is not finite"
            )));
        }
        out.push(ParticleRecord {
            position,
            velocity,
            density,
            pressure,
            acceleration,
            carried_kg,
            in_contact,
            wall,
            last_surface_point,
            last_contact_time_s,
            contact_time_s,
            resting_time_s,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<ParticleRecord> {
        (0..3)
            .map(|i| ParticleRecord {
                position: Vec3::new(i as f32, 0.1, -0.3),
                velocity: Vec3::new(0.0, -1.0 / 3.0, f32::MIN_POSITIVE),
                density: 1000.5,
                pressure: -3.25,
                acceleration: Vec3::splat(1e-30),
                carried_kg: [1.0 / 7.0; MAX_DIRT_KINDS],
                in_contact: i == 1,
                wall: (i == 1).then_some(0),
                last_surface_point: Vec3::ONE,
                last_contact_time_s: 0.1,
                contact_time_s: 0.2,
                resting_time_s: 0.3,
            })
            .collect()
    }

    #[test]
    fn round_trips_bit_exactly() {
        let records = sample();
        let bytes = encode(&records);
        assert_eq!(bytes.len(), HEADER_BYTES + 3 * RECORD_BYTES);
        let back = decode(Path::new("p.bin"), &bytes, 1).unwrap();
        assert_eq!(back, records);
    }

    #[test]
    fn corrupt_files_are_refused_with_the_file_name() {
        let bytes = encode(&sample());
        let p = Path::new("dir/particles.bin");
        for bad in [
            &bytes[..bytes.len() - 1],
            &bytes[..5],
            &b"garbage-garbage-garbage"[..],
        ] {
            let e = decode(p, bad, 1).unwrap_err().to_string();
            assert!(e.contains("dir/particles.bin"), "{e}");
        }
        // A wall index past the scene's walls.
        let e = decode(p, &bytes, 0).unwrap_err().to_string();
        assert!(e.contains("wall index"), "{e}");
    }
}
