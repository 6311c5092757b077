//! `wall`: how the fluid meets the objects.

use serde::{Deserialize, Serialize};

/// Fluid–object interaction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WallSection {
    /// The boundary method. Default `WallWeights`.
    pub boundary: BoundaryMethod,
    /// The paper's adhesion coefficient k_w (its "interfacial tension coefficient"), read as a
    /// force density: the pull towards the wall is `k_w · Z_w(d) / rho` m/s². The paper compares
    /// `100` (weak, well under g) with `10000` (strong, several g). Must be >= 0. Default `1000.0`,
    /// between the two.
    pub adhesion_k_w: f32,
    /// The wall's tangential drag c, 1/s, >= 0: within h of an object the velocity along its
    /// surface is divided by `1 + c w(d) dt` each step (implicit; w = 1 in the first layer,
    /// 0 at h), so water there slides under an acceleration a at about `a / c` whatever the
    /// time step (g / c = 0.33 m/s down a vertical wall at the default). Default `30.0`.
    pub drag_per_s: f32,
    /// Fraction of the tangential velocity removed when a particle hits an object or the ground
    /// (comes in faster than 0.5 m/s; slower contacts lose only their inward velocity).
    /// 0 ..= 1. Default `0.1`.
    pub impact_friction: f32,
    /// Stiffness of the film contact, as a multiple of `sph.stiffness_k`, >= 0: within half a
    /// spacing of an object the wall pushes water off with at least the contact pressure
    /// `ratio k (Z_rho(d) − Z_rho(s/2))`, however under-dense the water, so that adhesion against
    /// it sets where a film rests (`rainstain_wall::film`); 0 = off (the collision projection
    /// alone holds films). Default `0.0`: with the contact on, the water running off a sill
    /// drips clear of the wall below instead of wrapping round under the sill, and the streaks
    /// below it vanish (`scenes/sill_wall.ron`: streak figure 0.44 against 13.2 with it off).
    pub film_stiffness_ratio: f32,
    /// Coulomb friction coefficient of the wall, dimensionless, >= 0, loaded by the adhesion
    /// pull `k_w Z_w(d) / rho` (`rainstain_wall::pinning`): water pulled along an object by less
    /// than `pinning_mu × that pull` stays put, so strong adhesion holds water back. Default
    /// `0.005`: at the facade's k_w = 40000 it holds 3.2 m/s² per particle in contact, so water
    /// stands on gentle slopes (a 10° sill) and slows on a vertical wall without stopping;
    /// `0.02` pins drops of up to 8 particles on a vertical wall (`tests/tests/water_pinned_drop.rs`)
    /// but leaves every raindrop of a short shower where it lands.
    pub pinning_mu: f32,
}

impl Default for WallSection {
    fn default() -> Self {
        Self {
            boundary: BoundaryMethod::default(),
            adhesion_k_w: 1000.0,
            drag_per_s: 30.0,
            impact_friction: 0.1,
            film_stiffness_ratio: 0.0,
            pinning_mu: 0.005,
        }
    }
}

/// How walls act on the fluid: the name of a boundary method. Built in: `WallWeights` (Harada
/// et al. 2007 wall weight functions, tables of the distance to the wall: the paper's, the
/// default) and `BoundaryParticles` (sampled boundary particles on the object surface, for
/// comparison). A plugin's method is named the same way in a scene read with the table of the
/// app that registers it (`rainstain::Registry::boundary_method`); another name is an error at
/// its line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BoundaryMethod(&'static str);

impl BoundaryMethod {
    /// Harada et al. 2007 wall weight functions (the default).
    pub const WALL_WEIGHTS: BoundaryMethod = BoundaryMethod("WallWeights");
    /// Sampled boundary particles on the object surface.
    pub const BOUNDARY_PARTICLES: BoundaryMethod = BoundaryMethod("BoundaryParticles");

    /// The method called `name` (for code that builds scenes; a scene file's name is checked
    /// against its table when it is read).
    pub const fn named(name: &'static str) -> BoundaryMethod {
        BoundaryMethod(name)
    }

    /// The method's name, as scenes write it.
    pub fn name(&self) -> &'static str {
        self.0
    }
}

impl Default for BoundaryMethod {
    fn default() -> Self {
        Self::WALL_WEIGHTS
    }
}

impl Serialize for BoundaryMethod {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_unit_variant("BoundaryMethod", 0, self.0)
    }
}

impl<'de> Deserialize<'de> for BoundaryMethod {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Named;
        impl<'de> serde::de::Visitor<'de> for Named {
            type Value = BoundaryMethod;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a boundary method's name, such as `WallWeights`")
            }
            fn visit_enum<A: serde::de::EnumAccess<'de>>(
                self,
                data: A,
            ) -> Result<Self::Value, A::Error> {
                use serde::de::{Error, VariantAccess};
                let (crate::serde_util::VariantName(name), variant) = data.variant()?;
                variant.unit_variant()?;
                let kinds = crate::kinds::current_kinds();
                kinds
                    .find_boundary_method(&name)
                    .map(BoundaryMethod)
                    .ok_or_else(|| {
                        A::Error::custom(format!(
                            "unknown boundary method `{name}`: the methods are {}; a plugin's \
                             method is known to the app that registers it (`rainstain::Registry`)",
                            kinds.boundary_method_names().join(", ")
                        ))
                    })
            }
        }
        d.deserialize_enum("BoundaryMethod", &[], Named)
    }
}
