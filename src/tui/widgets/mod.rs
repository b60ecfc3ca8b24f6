//! One file per panel and overlay.

pub mod breakpoints;
pub mod design;
pub mod diagram;
pub mod functions;
pub mod help;
pub mod log;
pub mod part_view;
pub mod prompt;
pub mod stable_push;
pub mod state;
pub mod status;
pub mod timeline;
pub mod verdict;
