//! `FIELD` messages (`field_geometry`) read into the field config a team plays on. A message is
//! outside input: one whose sizes are not a field (`FieldConfig::check`) is refused, naming the
//! size.

use msgs::stp::FieldGeometry;
use vocab::config_file::FieldError;
use vocab::FieldConfig;

/// The field `message` describes; what a message does not carry (robots a team) from `base`.
pub fn field_of(message: &FieldGeometry, base: &FieldConfig) -> Result<FieldConfig, FieldError> {
    let field = FieldConfig {
        name: if message.name.is_empty() {
            base.name.clone()
        } else {
            message.name.clone()
        },
        length: message.length,
        width: message.width,
        boundary_width: message.boundary_width,
        goal_width: message.goal_width,
        goal_depth: message.goal_depth,
        goal_height: message.goal_height,
        penalty_area_depth: message.penalty_area_depth,
        penalty_area_width: message.penalty_area_width,
        center_circle_radius: message.center_circle_radius,
        robots_per_team: base.robots_per_team,
    };
    field.check()?;
    Ok(field)
}

/// `field` as a `FIELD` message (what a bridge publishes; tests build theirs with it).
pub fn message_of(field: &FieldConfig) -> FieldGeometry {
    FieldGeometry {
        name: field.name.clone(),
        length: field.length,
        width: field.width,
        boundary_width: field.boundary_width,
        goal_width: field.goal_width,
        goal_depth: field.goal_depth,
        goal_height: field.goal_height,
        penalty_area_depth: field.penalty_area_depth,
        penalty_area_width: field.penalty_area_width,
        center_circle_radius: field.center_circle_radius,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_reads_back_and_a_broken_one_is_refused_by_name() {
        let a = FieldConfig::division_a();
        let b = FieldConfig::division_b();
        assert_eq!(field_of(&message_of(&a), &a), Ok(a.clone()));
        // Robots a team is not in the message: the team's own number stays.
        let on_b = field_of(&message_of(&a), &b).expect("a field");
        assert_eq!(
            (on_b.length, on_b.robots_per_team),
            (a.length, b.robots_per_team)
        );
        let mut broken = message_of(&a);
        broken.goal_width = f64::NAN;
        let e = field_of(&broken, &b).expect_err("refused");
        assert!(e.to_string().contains("goal_width"), "{e}");
        let mut unnamed = message_of(&a);
        unnamed.name.clear();
        assert_eq!(field_of(&unnamed, &b).map(|f| f.name), Ok(b.name));
    }
}
