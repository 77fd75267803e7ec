//! The figures shown on screen and written to the state file: frame times, the last
//! step and cut with their phases, the solver's iterations and error.

use std::collections::VecDeque;

use incise::{CutReport, StepReport};

/// Frames the on-screen medians cover (a second at 60 Hz).
const RECENT_FRAMES: usize = 60;

/// A window of recent timings with their median.
#[derive(Clone, Debug, Default)]
pub struct Recent {
    values: VecDeque<f64>,
}

impl Recent {
    /// Add one timing, dropping the oldest past [`RECENT_FRAMES`].
    pub fn push(&mut self, value: f64) {
        if self.values.len() == RECENT_FRAMES {
            self.values.pop_front();
        }
        self.values.push_back(value);
    }

    /// The median of the window (0 when empty).
    pub fn median(&self) -> f64 {
        let mut sorted: Vec<f64> = self.values.iter().copied().collect();
        sorted.sort_by(f64::total_cmp);
        sorted.get(sorted.len() / 2).copied().unwrap_or(0.0)
    }

    /// How many timings the window holds.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// The largest value of the window (0 when empty).
    pub fn max(&self) -> f64 {
        self.values.iter().copied().fold(0.0, f64::max)
    }
}

/// What the testbed has measured and done.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    /// Wall time from one frame's start to the next's, ms.
    pub frame_ms: Recent,
    /// Wall time of a frame's own work (input, step, cut, drawing), ms.
    pub work_ms: Recent,
    /// Wall time of drawing, ms.
    pub draw_ms: Recent,
    /// Wall time of the steps, ms.
    pub step_ms: Recent,
    /// The last step.
    pub step: Option<StepReport>,
    /// The last cut (or stretch of a progressive cut) that changed the mesh.
    pub cut: Option<CutReport>,
    /// The drag cut in progress: its stretches so far, summed.
    pub drag: Option<CutReport>,
    /// Cuts made (a progressive cut counts once, when it ends).
    pub cuts: usize,
    /// The last step's relative error to the exact (direct) solve of its system, for
    /// an iterative solver (refreshed twice a second: it costs a direct solve).
    pub error_vs_direct: Option<f64>,
    /// Pieces (connected components) after the last frame.
    pub pieces: usize,
    /// Crack edges, counted when the topology changes.
    pub crack_edges: usize,
    /// Whether the mesh is conformal, checked when the topology changes.
    pub conformal: bool,
    /// The topology those two were counted for.
    pub counted_version: Option<u64>,
    /// Frames drawn.
    pub frames: u64,
    /// What the testbed last had to say (a refused cut, a mode change).
    pub message: String,
}

impl Stats {
    /// Take a cut's report in.
    pub fn cut_made(&mut self, report: CutReport) {
        if report.changed {
            self.cut = Some(report);
        }
    }

    /// Take one stretch of a drag cut in: the figures show the drag's stretches summed
    /// (triangles crossed and made, each phase's time), the whole cut so far.
    pub fn stretch_made(&mut self, stretch: CutReport) {
        if !stretch.changed {
            return;
        }
        let total = self.drag.get_or_insert_with(CutReport::default);
        total.changed = true;
        total.crossed_triangles += stretch.crossed_triangles;
        total.new_triangles += stretch.new_triangles;
        total.new_vertices += stretch.new_vertices;
        total.crack_edges += stretch.crack_edges;
        total.snapped_vertices += stretch.snapped_vertices;
        total.max_deviation = total.max_deviation.max(stretch.max_deviation);
        total.pieces = stretch.pieces;
        let (t, s) = (&mut total.time_ms, &stretch.time_ms);
        t.locate += s.locate;
        t.triangulate += s.triangulate;
        t.separate += s.separate;
        t.refine += s.refine;
        t.assemble += s.assemble;
        t.total += s.total;
        self.cut = Some(total.clone());
    }

    /// The drag cut ended: its summed report.
    pub fn drag_ended(&mut self) -> Option<CutReport> {
        self.drag.take()
    }
}
