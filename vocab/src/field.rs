//! The SSL field: its dimensions as configured (`configs/field_div_b.ron`, `field_div_a.ron`)
//! and the predicates both the simulator and the AI need. Field frame: origin at the centre, x
//! along the long axis.

use serde::{Deserialize, Serialize};

/// The field: playing area, boundary, goals and penalty areas (`configs/field_div_*.ron`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldConfig {
    pub name: String,
    /// Along x, between the goal lines, m.
    pub length: f64,
    /// Along y, between the touch lines, m.
    pub width: f64,
    /// From the field lines to the walls, m.
    pub boundary_width: f64,
    pub goal_width: f64,
    pub goal_depth: f64,
    pub goal_height: f64,
    /// Along x, from the goal line into the field.
    pub penalty_area_depth: f64,
    /// Along y.
    pub penalty_area_width: f64,
    pub center_circle_radius: f64,
    pub robots_per_team: u32,
}

const BUILTIN_DIV_B: &str = include_str!("../../configs/field_div_b.ron");
const BUILTIN_DIV_A: &str = include_str!("../../configs/field_div_a.ron");

impl FieldConfig {
    /// Division B (9 x 6 m), as in `configs/field_div_b.ron` compiled in.
    pub fn division_b() -> FieldConfig {
        ron::from_str(BUILTIN_DIV_B).unwrap_or_else(|_| FieldConfig::fallback_b())
    }

    /// Division A (12 x 9 m), as in `configs/field_div_a.ron` compiled in.
    pub fn division_a() -> FieldConfig {
        ron::from_str(BUILTIN_DIV_A).unwrap_or_else(|_| FieldConfig::fallback_b())
    }

    /// The rules' Division B numbers (docs/ssl.md), should the compiled-in file ever fail to parse (a test
    /// checks it does not).
    fn fallback_b() -> FieldConfig {
        FieldConfig {
            name: "division_b".into(),
            length: 9.0,
            width: 6.0,
            boundary_width: 0.3,
            goal_width: 1.0,
            goal_depth: 0.18,
            goal_height: 0.155,
            penalty_area_depth: 1.0,
            penalty_area_width: 2.0,
            center_circle_radius: 0.5,
            robots_per_team: 6,
        }
    }

    pub fn half_length(&self) -> f64 {
        self.length / 2.0
    }

    pub fn half_width(&self) -> f64 {
        self.width / 2.0
    }

    /// The centre of the goal on the side of sign `side` (+1: positive x).
    pub fn goal_centre(&self, side: f64) -> (f64, f64) {
        (side * self.half_length(), 0.0)
    }

    /// Inside the penalty area on side `side`, grown by `margin`.
    pub fn in_penalty_area(&self, x: f64, y: f64, side: f64, margin: f64) -> bool {
        x * side >= self.half_length() - self.penalty_area_depth - margin
            && y.abs() <= self.penalty_area_width / 2.0 + margin
    }

    /// Inside the playing area (the lines belong to it), shrunk by `margin`.
    pub fn in_playing_area(&self, x: f64, y: f64, margin: f64) -> bool {
        x.abs() <= self.half_length() - margin && y.abs() <= self.half_width() - margin
    }

    /// Inside the goal on the side of sign `side`: behind the goal line, between the posts.
    pub fn in_goal(&self, x: f64, y: f64, side: f64) -> bool {
        x * side > self.half_length()
            && x * side <= self.half_length() + self.goal_depth
            && y.abs() < self.goal_width / 2.0
    }

    /// A field config from RON text, `name` (a file) in the error.
    pub fn from_ron(name: &str, text: &str) -> Result<FieldConfig, String> {
        let field: FieldConfig = ron::from_str(text).map_err(|e| format!("{name}:{e}"))?;
        field.check().map_err(|e| format!("{name}: {e}"))?;
        Ok(field)
    }

    /// Every size positive and finite, the areas inside the field.
    pub fn check(&self) -> Result<(), String> {
        let sizes = [
            ("length", self.length),
            ("width", self.width),
            ("goal_width", self.goal_width),
            ("goal_depth", self.goal_depth),
            ("penalty_area_depth", self.penalty_area_depth),
            ("penalty_area_width", self.penalty_area_width),
            ("center_circle_radius", self.center_circle_radius),
        ];
        for (name, v) in sizes {
            if !(v.is_finite() && v > 0.0 && v < 100.0) {
                return Err(format!("{name} must be positive and finite, is {v}"));
            }
        }
        if !(self.boundary_width.is_finite() && self.boundary_width >= 0.0) {
            return Err(format!(
                "boundary_width must be >= 0, is {}",
                self.boundary_width
            ));
        }
        if self.penalty_area_width >= self.width || self.goal_width >= self.width {
            return Err("the penalty area and the goal must be narrower than the field".into());
        }
        if 2.0 * self.penalty_area_depth >= self.length {
            return Err("the penalty areas must not meet".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compiled_in_fields_parse_and_have_the_rules_sizes() {
        let b: FieldConfig = ron::from_str(BUILTIN_DIV_B).expect("division B parses");
        assert_eq!((b.length, b.width, b.goal_width), (9.0, 6.0, 1.0));
        let a: FieldConfig = ron::from_str(BUILTIN_DIV_A).expect("division A parses");
        assert_eq!((a.length, a.width, a.robots_per_team), (12.0, 9.0, 11));
        assert!(b.in_penalty_area(4.2, 0.5, 1.0, 0.0) && !b.in_penalty_area(4.2, 0.5, -1.0, 0.0));
    }
}
