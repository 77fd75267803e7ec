//! The sheets and cuts the report examples share: the thesis's sheet hanging by its top
//! edge, the kirigami's slits, and the machine a report names.

use incise::{CutPath, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::Point2;

/// An `n` x `n` unit sheet pinned along its top edge, `fallen` steps of 1/60 s into its
/// fall, with room for cuts of `room` vertices (and twice as many triangles) reserved
/// first (none for 0).
pub fn hanging(n: usize, fallen: usize, room: usize) -> incise::Result<Simulation> {
    let mut sim = Simulation::new(
        Mesh::grid(n, n, 1.0, 1.0)?,
        Material::default(),
        SimConfig::default(),
    )?;
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true)?;
    if room > 0 {
        sim.prepare_for_cutting(room, 2 * room)?;
    }
    for _ in 0..fallen {
        sim.step(1.0 / 60.0)?;
    }
    Ok(sim)
}

/// The kirigami example's twenty staggered slits across the unit sheet.
pub fn kirigami_slits() -> incise::Result<Vec<CutPath>> {
    let mut slits = Vec::new();
    for row in 0..4 {
        for col in 0..5 {
            let y = 0.2 + 0.15 * row as f64;
            let x = 0.04 + 0.19 * col as f64 + if row % 2 == 1 { 0.095 } else { 0.0 };
            slits.push(CutPath::polyline(&[
                Point2::new(x, y),
                Point2::new(x + 0.14, y),
            ])?);
        }
    }
    Ok(slits)
}

/// The processor's model name, for a report's header.
pub fn machine() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into())
}
