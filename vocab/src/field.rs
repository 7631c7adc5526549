//! The SSL field: its dimensions as configured (`configs/field_div_b.ron`, `field_div_a.ron`)
//! and the predicates both the simulator and the AI need. Field frame: origin at the centre, x
//! along the long axis.

use serde::{Deserialize, Serialize};

use crate::config_file::{count, parse_ron, positive, within, FieldError};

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

    /// The penalty (defense) area on side `side` as `((x_min, x_max), half_width)`: from the
    /// goal line inwards, `half_width` either side of the x axis.
    pub fn penalty_area_bounds(&self, side: f64) -> ((f64, f64), f64) {
        let (line, inner) = (
            self.half_length(),
            self.half_length() - self.penalty_area_depth,
        );
        let xs = if side > 0.0 {
            (inner, line)
        } else {
            (-line, -inner)
        };
        (xs, self.penalty_area_width / 2.0)
    }

    /// The point of the penalty area on side `side` nearest to `(x, y)` (the point itself
    /// inside it).
    pub fn nearest_in_penalty_area(&self, x: f64, y: f64, side: f64) -> (f64, f64) {
        let ((x0, x1), half) = self.penalty_area_bounds(side);
        (x.clamp(x0, x1), y.clamp(-half, half))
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
        let field: FieldConfig = parse_ron(text, name)?;
        field.check().map_err(|e| format!("{name}: {e}"))?;
        Ok(field)
    }

    /// Every size finite and in its range (metres: the field at least 2 x 1 and below 100, the
    /// goal at least 0.2 wide and narrower than the field, at most 2 deep and high, the
    /// penalty areas inside the field with at least 1 m between them), 1 to 16 robots a team.
    /// An error names the field.
    pub fn check(&self) -> Result<(), FieldError> {
        within("length", self.length, 2.0, 100.0)?;
        within("width", self.width, 1.0, 100.0)?;
        within("boundary_width", self.boundary_width, 0.0, 10.0)?;
        within("goal_width", self.goal_width, 0.2, 100.0)?;
        positive("goal_depth", self.goal_depth, 2.0)?;
        positive("goal_height", self.goal_height, 2.0)?;
        positive("penalty_area_depth", self.penalty_area_depth, 100.0)?;
        positive("penalty_area_width", self.penalty_area_width, 100.0)?;
        positive("center_circle_radius", self.center_circle_radius, 100.0)?;
        count("robots_per_team", self.robots_per_team.into(), 1, 16)?;
        let narrower = |field: &str, v: f64| {
            if v < self.width {
                Ok(())
            } else {
                Err(FieldError::new(
                    field,
                    format!(
                        "{v}: the penalty area and the goal must be narrower than the field ({})",
                        self.width
                    ),
                ))
            }
        };
        narrower("penalty_area_width", self.penalty_area_width)?;
        narrower("goal_width", self.goal_width)?;
        if self.length - 2.0 * self.penalty_area_depth < 1.0 {
            return Err(FieldError::new(
                "penalty_area_depth",
                format!(
                    "{}: the penalty areas must leave at least 1 m between them (length {})",
                    self.penalty_area_depth, self.length
                ),
            ));
        }
        if self.center_circle_radius >= self.half_width() {
            return Err(FieldError::new(
                "center_circle_radius",
                format!(
                    "{}: the centre circle must fit inside the field (half width {})",
                    self.center_circle_radius,
                    self.half_width()
                ),
            ));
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
        assert_eq!((a.check(), b.check()), (Ok(()), Ok(())));
        assert_eq!(FieldConfig::fallback_b(), b);
    }

    #[test]
    fn every_number_of_the_field_files_is_checked() {
        // A field with its walls on the lines is allowed.
        let allowed = [("boundary_width", "0")];
        for (file, text) in [
            ("field_div_b.ron", BUILTIN_DIV_B),
            ("field_div_a.ron", BUILTIN_DIV_A),
        ] {
            let wrong = crate::config_file::senseless_values_accepted(
                file,
                text,
                &allowed,
                |name, text| FieldConfig::from_ron(name, text).map(|_| ()),
            );
            assert!(wrong.is_empty(), "{}", wrong.join("\n"));
        }
    }

    #[test]
    fn the_field_must_leave_room_for_play() {
        let b = FieldConfig::division_b();
        let mut narrow = b.clone();
        narrow.goal_width = 0.1;
        assert_eq!(narrow.check().expect_err("narrow").field, "goal_width");
        let mut deep = b.clone();
        deep.penalty_area_depth = 4.2;
        assert!(deep
            .check()
            .expect_err("deep")
            .message
            .contains("penalty areas"));
        let mut crowded = b;
        crowded.robots_per_team = 17;
        assert_eq!(crowded.check().expect_err("17").field, "robots_per_team");
    }

    #[test]
    fn the_penalty_area_bounds_agree_with_inside_and_nearest() {
        let f = FieldConfig::division_b();
        for side in [1.0, -1.0] {
            let ((x0, x1), half) = f.penalty_area_bounds(side);
            assert!((x1 - x0 - f.penalty_area_depth).abs() < 1e-12);
            assert!((half - f.penalty_area_width / 2.0).abs() < 1e-12);
            let centre = (0.5 * (x0 + x1), 0.0);
            assert!(f.in_penalty_area(centre.0, centre.1, side, 0.0));
            assert_eq!(f.nearest_in_penalty_area(centre.0, centre.1, side), centre);
            // From the field's centre, the nearest point is on the area's inner line.
            let (x, y) = f.nearest_in_penalty_area(0.0, 2.0, side);
            assert!((x.abs() - (f.half_length() - f.penalty_area_depth)).abs() < 1e-12);
            assert_eq!(y, half);
            assert!(f.in_penalty_area(x, y, side, 1e-12));
        }
    }
}
