//! What a run writes, planned once from the scene: the end outputs, time-lapse frames and
//! particle frames, into one output folder.

use std::path::{Path, PathBuf};

use bevy_ecs::prelude::*;
use rainstain_output::DirtPalette;
use rainstain_scene::Scene;
use rainstain_sph::FluidArrays;

use super::RunError;
use super::stats::ObjectVolume;
use crate::export::{
    DirtySurface, ExportPlan, FramePainter, dirty_surface, file_stem, palette_for,
    write_planned_outputs,
};
use crate::object_dirt::named_object_volumes;
use crate::output_format::OutputContext;
use crate::registry::Registry;
use crate::saved_scene::scene_as_run;

/// The outputs of one run: where they go, the scene they describe (with the run's cadence
/// overrides, as saved in its checkpoints and `scene.ron`), what the exports take of it
/// and the palette, fixed once before the first step.
pub struct OutputPlan {
    /// The output folder.
    pub dir: PathBuf,
    /// The scene as run (saved in checkpoints and `scene.ron`, handed to output formats).
    pub scene: Scene,
    /// What the renders and exports need of the scene.
    pub export: ExportPlan,
    /// The dirt colours of renders and exports.
    pub palette: DirtPalette,
    /// Paints the time-lapse frames (keeps each object's UVs between frames).
    frames: FramePainter,
}

impl OutputPlan {
    /// The plan for `scene` into `dir`; `checkpoint_every_s` overrides the scene's cadence
    /// (it is then part of the scene saved in checkpoints, so a resumed run keeps it).
    pub fn new(scene: &Scene, dir: &Path, checkpoint_every_s: Option<f32>) -> Self {
        let mut scene = scene.clone();
        if let Some(e) = checkpoint_every_s {
            scene.outputs.checkpoint_every_s = Some(e);
        }
        Self {
            dir: dir.to_path_buf(),
            palette: palette_for(&scene),
            export: ExportPlan::new(&scene),
            scene,
            frames: FramePainter::default(),
        }
    }

    /// Writes the end outputs of the run (renders, meshes, volumes, the scene's registered
    /// output formats, `scene.ron`) and returns the names of the files written.
    pub fn write_end(
        &self,
        world: &World,
        end: Vec<ObjectVolume>,
    ) -> Result<Vec<String>, RunError> {
        let surfaces = dirty_surfaces(end, self.export.outputs.dense_mesh)?;
        let mut files = write_planned_outputs(&self.export, &self.dir, &surfaces, &self.palette)?;
        files.extend(self.write_formats(world, &surfaces)?);
        // The scene as run, so `rainstain render` can rebuild the meshes.
        let scene_path = self.dir.join("scene.ron");
        rainstain_output::write_atomically(
            &scene_path,
            scene_as_run(&self.scene).to_ron_string().as_bytes(),
        )?;
        Ok(files
            .iter()
            .chain(std::iter::once(&scene_path))
            .map(|p| {
                p.file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default()
            })
            .collect())
    }

    /// The scene's `outputs.formats`, each by its registered writer (the registry the app
    /// was built with).
    fn write_formats(
        &self,
        world: &World,
        surfaces: &[DirtySurface],
    ) -> Result<Vec<PathBuf>, RunError> {
        let formats = &self.scene.outputs.formats;
        if formats.is_empty() {
            return Ok(Vec::new());
        }
        let registry = world.get_resource::<Registry>();
        let ctx = OutputContext {
            scene: &self.scene,
            dir: &self.dir,
            surfaces,
            palette: &self.palette,
            world,
        };
        let mut written = Vec::new();
        for (i, section) in formats.iter().enumerate() {
            let failed = |message: String| RunError::Format {
                field: format!("outputs.formats.{i}"),
                kind: section.kind().to_string(),
                message,
            };
            // An app built without a registry (not by `build_app_with`) has no writers.
            let kind = registry
                .ok_or_else(|| "the app holds no Registry, so no output format".to_string())
                .and_then(|r| r.need_output_format(section.kind()))
                .map_err(failed)?;
            written.extend(kind.write(section, &ctx).map_err(failed)?);
        }
        Ok(written)
    }

    /// A time-lapse frame: the first camera's view of the dirt now, as
    /// `timelapse/<camera>_<milliseconds>.png` (textures at most
    /// [`crate::export::FRAME_TEXTURE_PX`] texels a side).
    pub fn write_timelapse_frame(&self, world: &mut World, time_s: f64) -> Result<(), RunError> {
        let drawn: Vec<&str> = self
            .export
            .objects
            .iter()
            .map(|o| o.name.as_str())
            .collect();
        let surfaces = dirty_surfaces(named_object_volumes(world, &drawn), false)?;
        if surfaces.is_empty() {
            return Ok(());
        }
        let sub = self.dir.join("timelapse");
        super::make_dir(&sub)?;
        if let Some((camera, img)) =
            self.frames
                .first_view(&self.export, &surfaces, &self.palette)?
        {
            let ms = (time_s * 1000.0).round() as u64;
            let path = sub.join(format!("{}_{ms:07}.png", file_stem(&camera)));
            rainstain_output::write_png(&path, &img)?;
        }
        Ok(())
    }

    /// The particles now, as `particles/step_<n>.ply`: time, step, and per particle position,
    /// velocity, density and id (see `rainstain_output::write_particle_frame_ply`).
    pub fn write_particles(&self, world: &World, step: u64) -> Result<(), RunError> {
        let a = world.resource::<FluidArrays>();
        let time_s = world.resource::<rainstain_sph::SimClock>().time_s;
        let positions: Vec<glam::Vec3> = a.position.iter().map(|p| glam::Vec3::from(*p)).collect();
        let velocities: Vec<glam::Vec3> = a.velocity.iter().map(|v| glam::Vec3::from(*v)).collect();
        let ids: Vec<(u32, u32)> = a
            .entity
            .iter()
            .map(|e| (e.index_u32(), e.generation().to_bits()))
            .collect();
        let sub = self.dir.join("particles");
        super::make_dir(&sub)?;
        rainstain_output::write_particle_frame_ply(
            &sub.join(format!("step_{step:07}.ply")),
            &rainstain_output::ParticleFrame {
                time_s,
                step,
                positions: &positions,
                velocities: &velocities,
                densities: &a.density,
                ids: &ids,
            },
        )?;
        Ok(())
    }
}

/// The mesh objects' dirty surfaces, for rendering and export (walls without a mesh have none).
fn dirty_surfaces(volumes: Vec<ObjectVolume>, dense: bool) -> Result<Vec<DirtySurface>, RunError> {
    let mut surfaces = Vec::new();
    for (name, mesh, volume) in volumes {
        if let Some(mesh) = mesh {
            let mut m = (*mesh).clone();
            m.name = name;
            surfaces.push(dirty_surface(&m, volume, dense)?);
        }
    }
    Ok(surfaces)
}
