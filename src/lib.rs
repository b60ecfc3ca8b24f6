//! onejoc: plans and debugs sensorless part orienting with a one-joint
//! manipulator over a conveyor (Akella, Huang, Lynch, Mason).
//!
//! Data flows one way: part file -> [`part::Part`] ->
//! [`mechanics::PushFunction`] -> plan -> frame.

pub mod angle;
pub mod design;
pub mod diag;
pub mod files;
pub mod geom;
pub mod limits;
pub mod machine;
pub mod mechanics;
pub mod out;
pub mod part;
pub mod plan;
pub mod sim;
pub mod stability;
pub mod tui;
pub mod watch;

/// The bundled default part (`parts/right_triangle.toml`, compiled in), so a
/// fresh clone opens on something.
pub const DEFAULT_PART_TOML: &str = include_str!("../parts/right_triangle.toml");

/// The bundled default part, parsed.
pub fn default_part() -> part::Part {
    // The bundled file is tested to parse (tests/cli.rs); fall back to the
    // same triangle built in code rather than panic.
    part::parse_part(
        "parts/right_triangle.toml",
        DEFAULT_PART_TOML,
        "right_triangle",
    )
    .unwrap_or_else(|_| part::Part {
        name: "right triangle".into(),
        units: "mm".into(),
        outline: vec![
            nalgebra::Point2::new(0.0, 0.0),
            nalgebra::Point2::new(60.0, 0.0),
            nalgebra::Point2::new(0.0, 30.0),
        ],
        center: nalgebra::Point2::new(20.0, 10.0),
        center_given: false,
        center_uncertainty: 0.0,
        holes: vec![],
        tolerance: 0.01,
    })
}
