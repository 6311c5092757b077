//! The paper's experiment (§4): rain on the Stanford bunny with k_w = 100 against k_w = 10000,
//! everything else equal, from `scenes/bunny.ron` (shortened to 1.6 s). Asserts the stain
//! contrast and the streak figure on the bunny's chest (`rainstain_tests::chart`). Needs
//! `../shared/models`; skips without it.

use std::path::Path;

use rainstain::dirt::DirtLedger;
use rainstain::scene::Scene;
use rainstain_sph::{ParticleCounters, SimClock};
use rainstain_tests::chart::{ChartChange, bunny_charts, change_figure};

struct Outcome {
    stain_kg: f64,
    /// The streak figure of what the rain changed on the bunny's chest and front paws
    /// (`chart::bunny_charts`).
    chest: ChartChange,
    paws: ChartChange,
    dust_moved_kg: f64,
    inside: usize,
    conservation: f64,
    removed: u64,
}

/// The bunny's dirt store.
fn bunny_volume(world: &mut bevy_ecs::world::World) -> rainstain::dirt::DirtVolume {
    let mut q = world.query::<(&rainstain::wall::Wall, &rainstain::dirt::DirtVolume)>();
    q.iter(world)
        .find(|(w, _)| w.name == "bunny")
        .map(|(_, v)| v.clone())
        .expect("the bunny has a dirt store")
}

fn run(k_w: &str, model: &Path) -> Outcome {
    let scenes = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/bunny.ron");
    let mut scene = Scene::from_path(scenes).expect("bunny.ron parses");
    scene
        .apply_overrides([
            format!("objects.0.shape.path={}", model.display()),
            format!("wall.adhesion_k_w={k_w}"),
            "duration_s=1.6".to_string(),
            "emitters.0.stop_s=1.2".to_string(),
        ])
        .unwrap();
    let mut app = rainstain::build_app(&scene).expect("the scene builds");
    let world = app.world_mut();
    let mut seeded = None;
    let mut start = None;
    while world.resource::<SimClock>().time_s < scene.duration_s as f64 {
        rainstain::step(world).expect("no blow-up");
        let ledger = world.resource::<DirtLedger>();
        assert!(ledger.check(1e-6).is_ok(), "{:?}", ledger.check(1e-6));
        seeded.get_or_insert(ledger.by_name("insoluble").unwrap().on_surface_kg);
        if start.is_none() {
            start = Some(bunny_volume(world));
        }
    }
    let start = start.unwrap();
    let ledger = world.resource::<DirtLedger>().clone();
    let dust = ledger.by_name("insoluble").unwrap();
    // The stain on the bunny itself (the ground has a volume of its own).
    let mut q = world.query::<(&rainstain::wall::Wall, &rainstain::dirt::DirtVolume)>();
    let stain_kg = q
        .iter(world)
        .filter(|(w, _)| w.name == "bunny")
        .map(|(_, v)| v.channel_total_kg("soluble"))
        .sum();
    let (w, end) = q.iter(world).find(|(w, _)| w.name == "bunny").unwrap();
    let mesh = w.mesh.as_ref().unwrap();
    let charts = bunny_charts(mesh);
    let chart = |name: &str| {
        let (_, c) = charts
            .iter()
            .find(|(n, _)| *n == name)
            .expect("the bunny's charts");
        change_figure(c, mesh, &start, end)
    };
    let (chest, paws) = (chart("chest"), chart("paws"));
    Outcome {
        stain_kg,
        chest,
        paws,
        dust_moved_kg: seeded.unwrap() - dust.on_surface_kg + dust.carried_kg,
        inside: rainstain::wall::particles_inside(world),
        conservation: ledger.max_error(),
        removed: world.resource::<ParticleCounters>().left_domain,
    }
}

#[test]
fn strong_adhesion_keeps_more_water_on_the_bunny() {
    let model = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/models"))
        .join("stanford-bunny-closed.obj");
    if !model.exists() {
        eprintln!(
            "skipping: {} not found (../shared/models is missing)",
            model.display()
        );
        return;
    }
    let weak = run("100", &model);
    let strong = run("10000", &model);
    println!("chest, k_w = 100:   {}", weak.chest);
    println!("chest, k_w = 10000: {}", strong.chest);
    println!("paws,  k_w = 100:   {}", weak.paws);
    println!("paws,  k_w = 10000: {}", strong.paws);
    println!(
        "k_w = 100: stain {:.3e} kg, dust moved {:.3e} kg, {} left the domain; \
         k_w = 10000: stain {:.3e} kg, dust moved {:.3e} kg, {} left the domain",
        weak.stain_kg,
        weak.dust_moved_kg,
        weak.removed,
        strong.stain_kg,
        strong.dust_moved_kg,
        strong.removed
    );
    for o in [&weak, &strong] {
        assert_eq!(o.inside, 0, "no particle ends inside the bunny");
        assert!(o.conservation < 1e-6);
    }
    // Water that clings stays in contact longer and stains more (the paper's Fig. 5 contrast).
    assert!(
        strong.stain_kg > 1.3 * weak.stain_kg,
        "stain {} vs {}",
        strong.stain_kg,
        weak.stain_kg
    );
    // Issue 12 item 6: streaks down the chest at k_w 10000, fewer at 100. On the chest chart
    // (the surface under the chin, unrolled) the change at k_w 100 is a few percent of the
    // chest's dust and no longer than 3 mm (1.6 s; 0.07 and 15 mm on the full 4 s): hardly any
    // water runs over it (99 % of its points unchanged, 60 % at 10000). At 10000 water runs
    // down the chest and leaves stripes of deposit, half the dust strong and 2 cm long (1.4 and
    // 8 cm on 4 s).
    assert!(
        strong.chest.contrast() > 5.0 * weak.chest.contrast(),
        "chest change {} vs {}",
        strong.chest.contrast(),
        weak.chest.contrast()
    );
    assert!(
        strong.chest.figure.along_m > 3.0 * weak.chest.figure.along_m,
        "along the fall line {} m vs {} m",
        strong.chest.figure.along_m,
        weak.chest.figure.along_m
    );
    // Longer than wide: streaks, not spots (2.8 on 1.6 s, 7.4 on 4 s; STREAKS.md gives 8 or
    // more for streaks many times longer than wide).
    assert!(strong.chest.figure.anisotropy() > 2.0, "{}", strong.chest);
}
