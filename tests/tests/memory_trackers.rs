//! Long runs do not keep the removal records of despawned particles.

use bevy_app::App;
use glam::{Vec2, Vec3};
use rainstain::prelude::*;
use rainstain_emit::RainIntensity;

#[test]
fn removal_records_do_not_pile_up_over_a_run() {
    let mut app = App::new();
    app.insert_resource(DomainBox::open(
        Vec3::new(-0.5, 0.0, -0.5),
        Vec3::new(0.5, 1.0, 0.5),
    ));
    app.add_plugins(RainstainPlugins);
    app.finish();
    app.cleanup();
    let world = app.world_mut();
    // Rain through an open box: every drop falls out of the bottom and is despawned.
    world.spawn(
        RainEmitter::new(
            Vec2::splat(-0.4),
            Vec2::splat(0.4),
            0.9,
            RainIntensity::DropsPerSecondPerM2(3000.0),
            3,
        )
        .with_drop_speed(6.0),
    );
    let mut last_left = 0;
    for _ in 0..1500 {
        last_left = world.resource::<ParticleCounters>().left_domain;
        rainstain::step(world).unwrap();
    }
    let counters = *world.resource::<ParticleCounters>();
    let this_step = counters.left_domain - last_left;
    assert!(counters.left_domain > 300, "{counters:?}");
    // Only the last step's removals are still on record (as after a frame of `App::update`).
    let recorded = world.removed::<Position>().count() as u64;
    assert!(
        recorded <= this_step,
        "{recorded} records kept, {this_step} removed in the last step"
    );
}
