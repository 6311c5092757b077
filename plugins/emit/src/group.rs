//! [`EmitterPlugins`]: every emitter of this crate, as one plugin group.

use bevy_app::{PluginGroup, PluginGroupBuilder};

use crate::{BlockEmitterPlugin, DripLineEmitterPlugin, PointEmitterPlugin, RainEmitterPlugin};

/// The four standard emitters: rain, drip lines, point sources and blocks. Each plugin only acts
/// on entities with its component, so an unused one costs a near-empty query per step.
///
/// Swap one with `EmitterPlugins.build().disable::<RainEmitterPlugin>().add(MyRain)`.
pub struct EmitterPlugins;

impl PluginGroup for EmitterPlugins {
    fn build(self) -> PluginGroupBuilder {
        PluginGroupBuilder::start::<Self>()
            .add(RainEmitterPlugin)
            .add(DripLineEmitterPlugin)
            .add(PointEmitterPlugin)
            .add(BlockEmitterPlugin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::*;
    use crate::{BlockEmitter, DripLineEmitter, PointEmitter, RainEmitter, RainIntensity};
    use glam::{Vec2, Vec3};
    use rainstain_sph::prelude::*;

    fn spawn_all(w: &mut bevy_ecs::world::World) {
        w.spawn(RainEmitter::new(
            Vec2::splat(-0.5),
            Vec2::splat(0.5),
            1.5,
            RainIntensity::DropsPerSecondPerM2(500.0),
            1,
        ));
        w.spawn(DripLineEmitter::new(
            Vec3::new(-0.5, 1.2, 0.0),
            Vec3::new(0.5, 1.2, 0.0),
            200.0,
            2,
        ));
        w.spawn(PointEmitter::new(
            Vec3::new(0.0, 1.0, 0.8),
            100.0,
            Vec3::NEG_Y,
            3,
        ));
        w.spawn(BlockEmitter::new(
            Vec3::new(-0.1, 0.0, -0.1),
            Vec3::new(0.1, 0.1, 0.1),
        ));
    }

    #[test]
    fn all_four_emit() {
        let mut app = app(fixed_params(), EmitterPlugins);
        let w = app.world_mut();
        spawn_all(w);
        run_until(w, 0.1);
        // 10×5×10 block + 0.1 s of 500 + 200 + 100 drops/s.
        assert!(
            (emitted(w) as i64 - (500 + 80)).abs() <= 3,
            "{}",
            emitted(w)
        );
    }

    #[test]
    fn emitters_share_the_ceiling() {
        let mut app = app(fixed_params(), EmitterPlugins);
        let w = app.world_mut();
        w.resource_mut::<ParticleLimit>().max_particles = 520;
        spawn_all(w);
        for _ in 0..400 {
            rainstain_sph::step(w).unwrap();
            assert!(w.query::<&FluidParticle>().iter(w).count() <= 520);
        }
        assert_eq!(emitted(w), 520);
    }

    #[test]
    fn emitters_share_the_ceiling_within_one_step() {
        let mut app = app(fixed_params(), EmitterPlugins);
        let w = app.world_mut();
        w.resource_mut::<ParticleLimit>().max_particles = 300;
        // 200 drops each in the first step, from two emitter kinds.
        w.spawn(
            PointEmitter::new(Vec3::new(0.0, 1.0, 0.0), 400_000.0, Vec3::NEG_Y, 1).with_jitter(0.1),
        );
        w.spawn(DripLineEmitter::new(
            Vec3::new(-0.5, 1.2, 0.0),
            Vec3::new(0.5, 1.2, 0.0),
            400_000.0,
            2,
        ));
        rainstain_sph::step(w).unwrap();
        assert_eq!(w.query::<&FluidParticle>().iter(w).count(), 300);
        assert_eq!(emitted(w), 300);
    }
}
