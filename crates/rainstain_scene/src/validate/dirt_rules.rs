//! The checks of the built-in dirt model sections, one `impl` per kind. A plugin's kind
//! implements [`DirtRules`] beside its section struct.

use super::{Checker, norm};
use crate::schema::{InsolubleDirt, SectionValue, SolubleDirt};

/// What [`Scene::validate`](crate::Scene::validate) needs of a dirt model's section struct:
/// its own rules. Every kind implements it (`impl DirtRules for MossSection {}` for a kind
/// whose builder checks everything itself).
pub trait DirtRules: SectionValue {
    /// Adds the broken rules of the section at `at` (`dirt.1`) to `c`. Default: none.
    fn check(&self, at: &str, c: &mut Checker) {
        let _ = (at, c);
    }
}

impl DirtRules for InsolubleDirt {
    fn check(&self, at: &str, c: &mut Checker) {
        let f = |name: &str| format!("{at}.{name}");
        c.non_negative(&f("base_kg_m2"), self.base_kg_m2);
        c.non_negative(&f("exponent_p"), self.exponent_p);
        c.non_negative(&f("floor_kg_m2"), self.floor_kg_m2);
        if norm(self.up) == 0.0 {
            c.fail(f("up"), "must be a non-zero direction, got [0, 0, 0]");
        }
        c.non_negative(&f("pickup_per_m"), self.pickup_per_m);
        c.positive(&f("capacity_kg"), self.capacity_kg);
        c.non_negative(&f("deposit_speed_m_s"), self.deposit_speed_m_s);
        c.non_negative(&f("deposit_per_s"), self.deposit_per_s);
    }
}

impl DirtRules for SolubleDirt {
    fn check(&self, at: &str, c: &mut Checker) {
        c.positive(
            &format!("{at}.concentration_kg_m3"),
            self.concentration_kg_m3,
        );
        c.positive(&format!("{at}.transfer_per_s"), self.transfer_per_s);
    }
}
