//! A custom output format: every mesh object's per-vertex dirt as CSV (one row per vertex:
//! position in metres, then kg/m² per dirt channel), for a spreadsheet or a script. Its scene
//! section is `DirtCsv(...)` in `outputs.formats`, registered in `crate::registry` in one line;
//! the writer gets the run's end state through [`OutputContext`] and writes through
//! `rainstain::output::write_atomically`, so a failed run leaves no partial file.

use std::fmt::Write as _;
use std::path::PathBuf;

use rainstain::export::output_stem;
use rainstain::output_format::OutputContext;
use rainstain_scene::{Checker, OutputRules};
use serde::{Deserialize, Serialize};

/// Most decimals a value is written with.
pub const MAX_DECIMALS: u32 = 12;

/// The `DirtCsv(...)` section: which channels, how precisely.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DirtCsv {
    /// Decimals of every value (positions in metres, dirt in kg/m²), 0 ..= 12. Default `6`.
    pub decimals: u32,
    /// The dirt channels to write, in this order (`"insoluble"`, `"moss"`); empty (default) =
    /// every channel of the object.
    pub channels: Vec<String>,
}

impl Default for DirtCsv {
    fn default() -> Self {
        Self {
            decimals: 6,
            channels: Vec::new(),
        }
    }
}

impl OutputRules for DirtCsv {
    fn check(&self, at: &str, c: &mut Checker) {
        if self.decimals > MAX_DECIMALS {
            c.fail(
                format!("{at}.decimals"),
                format!("must be 0 ..= {MAX_DECIMALS}, got {}", self.decimals),
            );
        }
    }
}

impl DirtCsv {
    /// Writes `<object>_dirt.csv` for every mesh object; returns the files written. A channel
    /// the object does not have is an error naming the ones it has.
    pub fn write(&self, ctx: &OutputContext) -> Result<Vec<PathBuf>, String> {
        let mut written = Vec::new();
        for s in ctx.surfaces {
            let columns: Vec<&rainstain::output::VertexChannel> = if self.channels.is_empty() {
                s.channels.iter().collect()
            } else {
                self.channels
                    .iter()
                    .map(|name| {
                        s.channels.iter().find(|c| &c.name == name).ok_or_else(|| {
                            let have: Vec<&str> =
                                s.channels.iter().map(|c| c.name.as_str()).collect();
                            format!(
                                "channels: object `{}` has no dirt channel `{name}` (it has: {})",
                                s.name,
                                have.join(", ")
                            )
                        })
                    })
                    .collect::<Result<_, _>>()?
            };
            let d = self.decimals as usize;
            let mut text = String::from("x_m,y_m,z_m");
            for c in &columns {
                let _ = write!(text, ",{}_kg_m2", c.name);
            }
            text.push('\n');
            for (i, p) in s.mesh.positions.iter().enumerate() {
                let _ = write!(text, "{:.d$},{:.d$},{:.d$}", p.x, p.y, p.z);
                for c in &columns {
                    let _ = write!(text, ",{:.d$}", c.kg_m2[i]);
                }
                text.push('\n');
            }
            let path = ctx
                .dir
                .join(format!("{}_dirt.csv", output_stem(ctx.scene, &s.name)));
            rainstain::output::write_atomically(&path, text.as_bytes())
                .map_err(|e| e.to_string())?;
            written.push(path);
        }
        Ok(written)
    }
}
