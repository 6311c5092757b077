//! `rainstain render DIR`: re-renders saved results, for instance with other cameras.

use std::path::PathBuf;

use clap::Args;
use rainstain::export::{
    ExportPlan, dirty_surface, file_stem, output_stem, palette_for, render_views,
};
use rainstain::scene_build::object_meshes;
use rainstain_output::{read_volume, write_png};
use rainstain_scene::Scene;

/// Options of `rainstain render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A folder written by `rainstain run` (it holds scene.ron and the volume_*.ron files).
    pub dir: PathBuf,
    /// Where the images go (default: DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overrides a field of the saved scene, e.g. cameras or `outputs.image_px=512`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub sets: Vec<String>,
}

/// Re-renders the saved dirt volumes onto the scene's meshes.
pub fn run(args: &RenderArgs) -> Result<(), String> {
    let scene_path = args.dir.join("scene.ron");
    let mut scene = Scene::from_path(&scene_path).map_err(|e| e.to_string())?;
    scene
        .apply_overrides(args.sets.iter())
        .map_err(|e| e.to_string())?;
    let meshes = object_meshes(&scene).map_err(|e| e.to_string())?;
    let mut surfaces = Vec::new();
    for mesh in meshes {
        let header = args
            .dir
            .join(format!("volume_{}.ron", output_stem(&scene, &mesh.name)));
        if !header.exists() {
            return Err(format!(
                "{}: missing: the run did not save a dirt volume for object `{}` (outputs.volume)",
                header.display(),
                mesh.name
            ));
        }
        let volume = read_volume(&header).map_err(|e| e.to_string())?;
        surfaces.push(dirty_surface(&mesh, volume, false).map_err(|e| e.to_string())?);
    }
    let out = args.out.clone().unwrap_or_else(|| args.dir.clone());
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    for (name, img) in render_views(&ExportPlan::new(&scene), &surfaces, &palette_for(&scene))
        .map_err(|e| e.to_string())?
    {
        let path = out.join(format!("render_{}.png", file_stem(&name)));
        write_png(&path, &img).map_err(|e| e.to_string())?;
        println!("{}", path.display());
    }
    Ok(())
}
