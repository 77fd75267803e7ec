//! Scene files and run reports: the library side of the scene runner
//! (`examples/scene.rs`), so the same contract is testable and fuzzable.
//!
//! [`Scene`] is the parsed, typed scene file (documented in
//! `docs/scene-format.md`); [`Scene::run`] builds and runs it and returns every output
//! file in memory, so a failed run writes nothing; [`RunOutput::write_to`] puts them on
//! disk. This module sits on top of the others and nothing below it imports it.

mod paths;
mod report;
mod run;
mod schema;

pub use paths::ResolvedCut;
pub use report::{
    AreaRatioReport, AspectRatioReport, ConditionReport, CutEntry, CutTimes, IterationStats,
    Report, StepTimes, StepsReport,
};
pub use run::RunOutput;
pub use schema::{
    CutSpec, DumpSpec, MeshSpec, PinSpec, RefineSpec, Scene, SegmentSpec, Side, SolverSpec, Space,
};
