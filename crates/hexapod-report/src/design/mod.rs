//! Design analysis for people: every figure of `hexapod workspace` in one
//! serializable struct (the JSON keys of `docs/design-analysis.md`), the
//! pictures of the workspace (slices, the orientation workspace, the force
//! envelope) and the report's section on the shipped machines.

pub mod figures;
pub mod page;
pub mod plots;

pub use figures::{workspace_figures, FiguresError, WorkspaceFigures};
