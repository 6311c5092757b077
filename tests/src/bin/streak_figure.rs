//! `streak_figure OUT_DIR`: the streak figure (STREAKS.md) below every sill of a finished run,
//! read from `OUT_DIR/scene.ron` and `OUT_DIR/volume_<object>.ron`: of the insoluble dirt, and
//! of the deposit (the dirt above the face's starting dust: the dark streaks). With `--png`, each window's
//! insoluble surface density is also written as `OUT_DIR/streaks_<sill>.png` (grey, white =
//! twice the window's mean; one pixel per 2 mm sample); with `--csv`, the samples themselves
//! (kg/m², one row of the grid per line, top row first) as `OUT_DIR/streaks_<sill>.csv`.
//! With `--objects`, also the figures of each object loaded from a mesh file, of the change from
//! the seeded state (which it rebuilds from the scene): as a whole (the dirt's gradient across
//! the fall line over along it on its faces steeper than 45°: `object_fall_line_anisotropy`),
//! and on its charts (`rainstain_tests::chart`: the steep surface unrolled about the vertical
//! axis, `all` of it and the bunny's `chest` and `paws`; with `--png` / `--csv` each chart's
//! change is written as `chart_<object>_<chart>.png` / `.csv`).

use std::path::PathBuf;

use rainstain_tests::streaks::{
    deposit_figure, ensure_area, figure, initial_kg_m2, sill_windows, window_samples,
};

fn main() {
    let Some(dir) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: streak_figure OUT_DIR");
        std::process::exit(2);
    };
    let scene = match rainstain::scene::Scene::from_path(dir.join("scene.ron")) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let meshes = match rainstain::scene_build::object_meshes(&scene) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let mut ratios = Vec::new();
    for w in sill_windows(&scene, &meshes) {
        let name = &scene.objects[w.object].name;
        let stem = rainstain::export::file_stem(name);
        let path = dir.join(format!("volume_{stem}.ron"));
        let mut volume = match rainstain::output::read_volume(&path) {
            Ok(v) => v,
            Err(e) => {
                eprintln!("{}: {e}", path.display());
                std::process::exit(2);
            }
        };
        ensure_area(&mut volume, &meshes[w.object]);
        let f = figure(&volume, &w.window);
        let (png, csv) = (
            std::env::args().any(|a| a == "--png"),
            std::env::args().any(|a| a == "--csv"),
        );
        if png || csv {
            let (cols, rows) = w.window.grid();
            let samples = window_samples(&volume, &w.window);
            if png {
                let mut img =
                    rainstain::output::RgbImage::filled(cols as u32, rows as u32, [0, 0, 0]);
                for (i, v) in samples.iter().enumerate() {
                    let g = (255.0 * v / (2.0 * f.mean_kg_m2).max(1e-30)).clamp(0.0, 255.0) as u8;
                    img.put((i % cols) as u32, (i / cols) as u32, [g, g, g]);
                }
                let out = dir.join(format!("streaks_{}.png", w.name));
                if let Err(e) = rainstain::output::write_png(&out, &img) {
                    eprintln!("{}: {e}", out.display());
                }
            }
            if csv {
                let text: String = samples
                    .chunks(cols)
                    .map(|row| {
                        let row: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
                        row.join(",") + "\n"
                    })
                    .collect();
                let out = dir.join(format!("streaks_{}.csv", w.name));
                if let Err(e) = std::fs::write(&out, text) {
                    eprintln!("{}: {e}", out.display());
                }
            }
        }
        let d = deposit_figure(&volume, &w.window, initial_kg_m2(&scene, w.window.normal));
        println!("{:<14} dirt    {f}", w.name);
        println!("{:<14} deposit {d}", w.name);
        ratios.push((f.anisotropy(), d.anisotropy()));
    }
    if std::env::args().any(|a| a == "--objects") {
        print_object_figures(&dir, &scene, &meshes);
    }
    if !ratios.is_empty() {
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        println!(
            "median anisotropy: dirt {:.2}, deposit {:.2}",
            median(ratios.iter().map(|r| r.0).collect()),
            median(ratios.iter().map(|r| r.1).collect())
        );
    }
}

/// The whole-object figure of every mesh object: the seeded store comes from building the
/// scene and taking one step (seeding happens there), the end state from the run's volume.
fn print_object_figures(
    dir: &std::path::Path,
    scene: &rainstain::scene::Scene,
    meshes: &[rainstain::mesh::TriMesh],
) {
    let mut app = match rainstain::build_app(scene) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let world = app.world_mut();
    if let Err(e) = rainstain::step(world) {
        eprintln!("{e}");
        std::process::exit(2);
    }
    let mut q = world.query::<(&rainstain::wall::Wall, &rainstain::dirt::DirtVolume)>();
    for (i, o) in scene.objects.iter().enumerate() {
        // The figure reads the dirt at the vertices: only a scanned mesh is fine enough (the
        // procedural shapes have faces far larger than any streak).
        if !matches!(o.shape, rainstain::scene::Shape::Mesh(_)) {
            continue;
        }
        let Some(start) = q
            .iter(world)
            .find(|(w, _)| w.name == o.name)
            .map(|(_, v)| v.clone())
        else {
            continue;
        };
        let stem = rainstain::export::file_stem(&o.name);
        let path = dir.join(format!("volume_{stem}.ron"));
        match rainstain::output::read_volume(&path) {
            Ok(end) => {
                println!(
                    "{:<14} object  fall-line figure of the change {:.2}",
                    o.name,
                    rainstain_tests::streaks::object_fall_line_anisotropy(&meshes[i], &start, &end)
                );
                print_charts(dir, &o.name, &meshes[i], &start, &end);
            }
            Err(e) => eprintln!("{}: {e}", path.display()),
        }
    }
}

/// The chart figures of one object (`rainstain_tests::chart`), and with `--png` each chart's
/// change as `OUT_DIR/chart_<object>_<chart>.png` (mid grey = no change, white / black = a gain
/// / loss of twice the chart's mean starting dust or more, blue = off the chart; one pixel per
/// 2 mm, the top row first) and with `--csv` as `.csv` (kg/m², empty off the chart).
fn print_charts(
    dir: &std::path::Path,
    name: &str,
    mesh: &rainstain::mesh::TriMesh,
    start: &rainstain::dirt::DirtVolume,
    end: &rainstain::dirt::DirtVolume,
) {
    use rainstain_tests::chart::{change_figure, change_samples, named_charts};
    let png = std::env::args().any(|a| a == "--png");
    for (chart_name, chart) in named_charts(mesh) {
        let (cols, rows) = chart.grid();
        let samples = change_samples(&chart, mesh, start, end);
        let f = change_figure(&chart, mesh, start, end);
        let on = samples.iter().flatten().count();
        println!(
            "{name:<14} chart {chart_name:<6} change {f}, {:.0} % on the chart",
            100.0 * on as f64 / samples.len().max(1) as f64
        );
        let stem = rainstain::export::file_stem(name);
        if std::env::args().any(|a| a == "--csv") {
            let text: String = samples
                .chunks(cols)
                .map(|row| {
                    let row: Vec<String> = row
                        .iter()
                        .map(|v| v.map_or(String::new(), |v| format!("{v:e}")))
                        .collect();
                    row.join(",") + "\n"
                })
                .collect();
            let out = dir.join(format!("chart_{stem}_{chart_name}.csv"));
            if let Err(e) = std::fs::write(&out, text) {
                eprintln!("{}: {e}", out.display());
            }
        }
        if !png {
            continue;
        }
        // One scale for every run of a scene: the start is the same.
        let scale = (2.0 * f.start_kg_m2).max(1e-30);
        let mut img = rainstain::output::RgbImage::filled(cols as u32, rows as u32, [40, 60, 140]);
        for (i, v) in samples.iter().enumerate() {
            if let Some(v) = v {
                let g = (127.5 + 127.5 * v / scale).clamp(0.0, 255.0) as u8;
                img.put((i % cols) as u32, (i / cols) as u32, [g, g, g]);
            }
        }
        let out = dir.join(format!("chart_{stem}_{chart_name}.png"));
        if let Err(e) = rainstain::output::write_png(&out, &img) {
            eprintln!("{}: {e}", out.display());
        }
    }
}
