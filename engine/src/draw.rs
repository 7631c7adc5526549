//! Debug drawing for `stp view`: shapes that skills, roles and plays draw each frame, sent on
//! `DEBUG` as one `stp.debug_shapes` a frame and team. A shape lives for its frame unless it is
//! kept; a shape with a key replaces the earlier ones of its source with that key.
//!
//! Skills draw in [`crate::skill::Skill::draw`] (by default, a planning skill draws its plan),
//! roles in [`crate::role::Role::draw`], plays with Lua's `vis` module.

use msgs::stp::{DebugShape, DebugShapes};
use vocab::TeamColor;

/// The most shapes one source sends a frame; more are dropped and counted (a play drawing in a
/// loop must not flood the wire or the viewer).
pub const MAX_SHAPES_PER_FRAME: usize = 2000;
/// The most points one shape has.
pub const MAX_POINTS: usize = 4096;
/// The longest key, layer or text, bytes.
pub const MAX_TEXT: usize = 256;

/// RGBA, 8 bits each (`0xRRGGBBAA`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour(pub u32);

impl Colour {
    pub const WHITE: Colour = Colour(0xffff_ffff);
    pub const BLACK: Colour = Colour(0x0000_00ff);
    pub const RED: Colour = Colour(0xe53e_3eff);
    pub const GREEN: Colour = Colour(0x38a1_69ff);
    pub const BLUE: Colour = Colour(0x3182_ceff);
    pub const YELLOW: Colour = Colour(0xecc9_4bff);
    pub const ORANGE: Colour = Colour(0xdd6b_20ff);
    pub const PURPLE: Colour = Colour(0x805a_d5ff);
    pub const CYAN: Colour = Colour(0x00b5_d8ff);
    pub const GREY: Colour = Colour(0xa0ae_c0ff);

    const NAMED: [(&'static str, Colour); 10] = [
        ("white", Colour::WHITE),
        ("black", Colour::BLACK),
        ("red", Colour::RED),
        ("green", Colour::GREEN),
        ("blue", Colour::BLUE),
        ("yellow", Colour::YELLOW),
        ("orange", Colour::ORANGE),
        ("purple", Colour::PURPLE),
        ("cyan", Colour::CYAN),
        ("grey", Colour::GREY),
    ];

    /// A colour from a name (`red`) or `#rrggbb` / `#rrggbbaa`.
    pub fn parse(text: &str) -> Result<Colour, String> {
        if let Some((_, c)) = Colour::NAMED.iter().find(|(n, _)| *n == text) {
            return Ok(*c);
        }
        let bad = || {
            let names: Vec<&str> = Colour::NAMED.iter().map(|(n, _)| *n).collect();
            format!(
                "colour {text:?}: not #rrggbb, #rrggbbaa or one of {}",
                names.join(", ")
            )
        };
        let hex = text.strip_prefix('#').ok_or_else(bad)?;
        if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(bad());
        }
        let value = u32::from_str_radix(hex, 16).map_err(|_| bad())?;
        match hex.len() {
            6 => Ok(Colour(value << 8 | 0xff)),
            8 => Ok(Colour(value)),
            _ => Err(bad()),
        }
    }

    /// The same colour with alpha `alpha` (0-1).
    pub fn with_alpha(self, alpha: f64) -> Colour {
        let a = (alpha.clamp(0.0, 1.0) * 255.0).round() as u32;
        Colour(self.0 & 0xffff_ff00 | a)
    }
}

/// One shape, built with its constructor and the setters.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape(DebugShape);

impl Shape {
    fn new(kind: i8, layer: &str, points: &[[f64; 2]]) -> Shape {
        Shape(DebugShape {
            kind,
            layer: clip(layer),
            key: String::new(),
            colour: Colour::WHITE.0 as i32,
            filled: false,
            keep: false,
            team: DebugShape::TEAM_NONE,
            robot: -1,
            size: 0.0,
            radius: 0.0,
            num_points: points.len().min(MAX_POINTS) as i32,
            x: points
                .iter()
                .take(MAX_POINTS)
                .map(|p| p[0] as f32)
                .collect(),
            y: points
                .iter()
                .take(MAX_POINTS)
                .map(|p| p[1] as f32)
                .collect(),
            num_values: 0,
            values: Vec::new(),
            text: String::new(),
        })
    }

    pub fn line(layer: &str, from: impl Into<[f64; 2]>, to: impl Into<[f64; 2]>) -> Shape {
        Shape::new(DebugShape::LINE, layer, &[from.into(), to.into()])
    }

    pub fn circle(layer: &str, centre: impl Into<[f64; 2]>, radius: f64) -> Shape {
        let mut s = Shape::new(DebugShape::CIRCLE, layer, &[centre.into()]);
        s.0.radius = radius as f32;
        s
    }

    pub fn polyline(layer: &str, points: &[[f64; 2]]) -> Shape {
        Shape::new(DebugShape::POLYLINE, layer, points)
    }

    pub fn polygon(layer: &str, points: &[[f64; 2]]) -> Shape {
        Shape::new(DebugShape::POLYGON, layer, points)
    }

    pub fn text(layer: &str, at: impl Into<[f64; 2]>, text: &str) -> Shape {
        let mut s = Shape::new(DebugShape::TEXT, layer, &[at.into()]);
        s.0.text = clip(text);
        s
    }

    /// A heat map: square cells of side `side` centred on the points, each with a value from 0
    /// (cold) to 1 (hot).
    pub fn cells(layer: &str, side: f64, cells: &[([f64; 2], f64)]) -> Shape {
        let points: Vec<[f64; 2]> = cells.iter().map(|(p, _)| *p).collect();
        let mut s = Shape::new(DebugShape::CELLS, layer, &points);
        s.0.size = side as f32;
        s.0.values = cells
            .iter()
            .take(MAX_POINTS)
            .map(|(_, v)| v.clamp(0.0, 1.0) as f32)
            .collect();
        s.0.num_values = s.0.values.len() as i32;
        s
    }

    pub fn colour(mut self, colour: Colour) -> Shape {
        self.0.colour = colour.0 as i32;
        self
    }

    pub fn key(mut self, key: &str) -> Shape {
        self.0.key = clip(key);
        self
    }

    /// Lives until a shape with its key replaces it (or its source clears what it kept).
    pub fn keep(mut self) -> Shape {
        self.0.keep = true;
        self
    }

    pub fn filled(mut self) -> Shape {
        self.0.filled = true;
        self
    }

    /// Line width, text height or cell side, m.
    pub fn size(mut self, size: f64) -> Shape {
        self.0.size = size as f32;
        self
    }

    /// The robot the shape belongs to (the page shows it with that robot's details).
    pub fn owner(mut self, team: TeamColor, id: u32) -> Shape {
        self.0.team = team.wire();
        self.0.robot = id as i32;
        self
    }

    /// A robot of the drawing team (a play's shapes: the team fills in its colour).
    pub fn robot(mut self, id: u32) -> Shape {
        self.0.robot = id as i32;
        self
    }

    /// Whether every number is finite.
    fn is_finite(&self) -> bool {
        let s = &self.0;
        s.size.is_finite()
            && s.radius.is_finite()
            && s.x
                .iter()
                .chain(&s.y)
                .chain(&s.values)
                .all(|v| v.is_finite())
    }

    pub fn message(&self) -> &DebugShape {
        &self.0
    }
}

/// The longest prefix of `text` within [`MAX_TEXT`] bytes, cut at a character boundary.
fn clip(text: &str) -> String {
    let mut end = text.len().min(MAX_TEXT);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    text[..end].to_string()
}

/// One frame's shapes of one source.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Drawing {
    shapes: Vec<DebugShape>,
    dropped: u64,
    clear_kept: bool,
}

impl Drawing {
    /// Adds a shape; one past [`MAX_SHAPES_PER_FRAME`], or with a number that is not finite, is
    /// dropped and counted.
    pub fn add(&mut self, shape: Shape) {
        if self.shapes.len() >= MAX_SHAPES_PER_FRAME || !shape.is_finite() {
            self.dropped += 1;
            return;
        }
        self.shapes.push(shape.0);
    }

    /// Forget every shape this source kept before this frame's.
    pub fn clear_kept(&mut self) {
        self.clear_kept = true;
    }

    /// Gives the shapes owned by a robot of no team the team `team`.
    pub fn own_robots(&mut self, team: TeamColor) {
        for s in self.shapes.iter_mut().filter(|s| s.robot >= 0) {
            if s.team == DebugShape::TEAM_NONE {
                s.team = team.wire();
            }
        }
    }

    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty() && !self.clear_kept
    }

    /// Shapes dropped (over the limit, or not finite) since the drawing was made.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    pub fn shapes(&self) -> &[DebugShape] {
        &self.shapes
    }

    /// The message of this drawing.
    pub fn into_message(self, frame_number: i64, sim_time: f64, source: &str) -> DebugShapes {
        DebugShapes {
            frame_number,
            sim_time,
            source: clip(source),
            clear_kept: self.clear_kept,
            num_shapes: self.shapes.len() as i32,
            shapes: self.shapes,
        }
    }
}

/// Draws a plan (layer `plan`): a line from the robot to where it steers now, and the target
/// with its heading.
pub fn plan(
    out: &mut Drawing,
    team: TeamColor,
    id: u32,
    from: [f64; 2],
    steer_to: [f64; 2],
    target: [f64; 3],
) {
    let colour = match team {
        TeamColor::Yellow => Colour::YELLOW,
        TeamColor::Blue => Colour::CYAN,
    }
    .with_alpha(0.8);
    out.add(
        Shape::line("plan", from, steer_to)
            .colour(colour.with_alpha(0.5))
            .owner(team, id),
    );
    let [x, y, theta] = target;
    out.add(
        Shape::circle("plan", [x, y], 0.03)
            .colour(colour)
            .owner(team, id),
    );
    out.add(
        Shape::line(
            "plan",
            [x, y],
            [x + 0.09 * theta.cos(), y + 0.09 * theta.sin()],
        )
        .colour(colour)
        .owner(team, id),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_parse_names_and_hex_and_refuse_the_rest() {
        assert_eq!(Colour::parse("red"), Ok(Colour::RED));
        assert_eq!(Colour::parse("#102030"), Ok(Colour(0x1020_30ff)));
        assert_eq!(Colour::parse("#10203040"), Ok(Colour(0x1020_3040)));
        for bad in [
            "", "#12", "#1234567", "#gg0000", "#+12345", "crimson", "102030",
        ] {
            let e = Colour::parse(bad).unwrap_err();
            assert!(e.contains("colour"), "{bad}: {e}");
        }
        assert_eq!(Colour::RED.with_alpha(0.0).0 & 0xff, 0);
    }

    #[test]
    fn a_drawing_drops_shapes_past_its_limit_and_those_not_finite() {
        let mut d = Drawing::default();
        d.add(Shape::circle("x", [f64::NAN, 0.0], 1.0));
        d.add(Shape::line("x", [0.0, 0.0], [1.0, f64::INFINITY]));
        for i in 0..MAX_SHAPES_PER_FRAME + 5 {
            d.add(Shape::text("x", [0.0, 0.0], &i.to_string()).key("k"));
        }
        assert_eq!(d.len(), MAX_SHAPES_PER_FRAME);
        assert_eq!(d.dropped(), 7);
        let m = d.into_message(3, 0.5, "yellow");
        assert_eq!(m.num_shapes as usize, m.shapes.len());
        assert_eq!(m.frame_number, 3);
    }

    #[test]
    fn long_text_is_clipped_at_a_character_boundary() {
        let long = "é".repeat(MAX_TEXT);
        let s = Shape::text("layer", [0.0, 0.0], &long);
        assert!(s.message().text.len() <= MAX_TEXT);
        assert!(s.message().text.chars().all(|c| c == 'é'));
    }
}
