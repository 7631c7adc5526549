//! The debug shapes a viewer shows: per source, this frame's shapes and the kept ones. A shape
//! with a key replaces every earlier shape of its source with that key, kept or not.

use std::collections::BTreeMap;

use msgs::stp::{DebugShape, DebugShapes};

/// The most kept shapes one source may hold; the oldest go first past it.
pub const MAX_KEPT: usize = 5000;
/// The most sources shown; a new one past it is refused.
pub const MAX_SOURCES: usize = 32;
/// The most points a shape may have.
pub const MAX_POINTS: usize = 4096;

#[derive(Debug, Clone, Default, PartialEq)]
struct Source {
    frame: Vec<DebugShape>,
    /// Kept shapes in the order drawn.
    kept: Vec<DebugShape>,
}

/// Every source's shapes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ShapeStore {
    sources: BTreeMap<String, Source>,
}

/// Why a drawing was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    #[error("source {origin:?}: shape {index}: {detail}")]
    Shape {
        origin: String,
        index: usize,
        detail: String,
    },
    #[error("source {origin:?}: more than {MAX_SOURCES} sources drawing")]
    TooManySources { origin: String },
}

/// Whether a shape can be drawn: a known kind, finite numbers, points and values agreeing.
fn check(shape: &DebugShape) -> Result<(), String> {
    let points = shape.x.len();
    let needed = match shape.kind {
        DebugShape::LINE => 2,
        DebugShape::CIRCLE | DebugShape::TEXT => 1,
        DebugShape::POLYLINE => 2,
        DebugShape::POLYGON => 3,
        DebugShape::CELLS => 1,
        k => return Err(format!("kind {k} is no shape")),
    };
    if points < needed || points > MAX_POINTS {
        return Err(format!(
            "kind {} needs {needed} to {MAX_POINTS} points, has {points}",
            shape.kind
        ));
    }
    if shape.kind == DebugShape::CELLS && shape.values.len() != points {
        return Err(format!(
            "cells: {} values for {points} cells",
            shape.values.len()
        ));
    }
    let numbers = [shape.size, shape.radius];
    if !shape
        .x
        .iter()
        .chain(&shape.y)
        .chain(&shape.values)
        .chain(&numbers)
        .all(|v| v.is_finite())
    {
        return Err("a number is not finite".into());
    }
    if shape.size < 0.0 || shape.radius < 0.0 {
        return Err("a negative size or radius".into());
    }
    Ok(())
}

impl ShapeStore {
    /// Takes one frame's drawing of its source: the source's last frame's shapes go, its kept
    /// ones stay unless replaced by key or cleared. A drawing with a bad shape is refused whole.
    pub fn apply(&mut self, drawing: DebugShapes) -> Result<(), ShapeError> {
        for (index, shape) in drawing.shapes.iter().enumerate() {
            check(shape).map_err(|detail| ShapeError::Shape {
                origin: drawing.source.clone(),
                index,
                detail,
            })?;
        }
        if !self.sources.contains_key(&drawing.source) && self.sources.len() >= MAX_SOURCES {
            return Err(ShapeError::TooManySources {
                origin: drawing.source,
            });
        }
        let source = self.sources.entry(drawing.source).or_default();
        if drawing.clear_kept {
            source.kept.clear();
        }
        // Most drawings have no keys: their kept shapes join the kept ones and the rest become
        // the frame in place (a team draws hundreds of shapes a frame, a hundred frames a
        // second).
        if drawing.shapes.iter().all(|s| s.key.is_empty()) {
            let mut shapes = drawing.shapes;
            if shapes.iter().any(|s| s.keep) {
                shapes.retain_mut(|s| {
                    let keep = s.keep;
                    if keep {
                        source.kept.push(std::mem::take(s));
                    }
                    !keep
                });
            }
            source.frame = shapes;
        } else {
            source.frame.clear();
            for shape in drawing.shapes {
                if !shape.key.is_empty() {
                    source.kept.retain(|s| s.key != shape.key);
                    source.frame.retain(|s| s.key != shape.key);
                }
                if shape.keep {
                    source.kept.push(shape);
                } else {
                    source.frame.push(shape);
                }
            }
        }
        if source.kept.len() > MAX_KEPT {
            let extra = source.kept.len() - MAX_KEPT;
            source.kept.drain(..extra);
        }
        Ok(())
    }

    /// Every shape to draw now, sources in name order, kept before this frame's.
    pub fn all(&self) -> impl Iterator<Item = (&str, &DebugShape)> {
        self.sources.iter().flat_map(|(name, s)| {
            s.kept
                .iter()
                .chain(&s.frame)
                .map(move |shape| (name.as_str(), shape))
        })
    }

    pub fn len(&self) -> usize {
        self.sources
            .values()
            .map(|s| s.kept.len() + s.frame.len())
            .sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(key: &str, keep: bool, x: f32) -> DebugShape {
        DebugShape {
            kind: DebugShape::CIRCLE,
            key: key.into(),
            keep,
            num_points: 1,
            x: vec![x],
            y: vec![0.0],
            radius: 0.1,
            ..Default::default()
        }
    }

    fn drawing(source: &str, shapes: Vec<DebugShape>) -> DebugShapes {
        DebugShapes {
            source: source.into(),
            num_shapes: shapes.len() as i32,
            shapes,
            ..Default::default()
        }
    }

    fn xs(store: &ShapeStore) -> Vec<f32> {
        store.all().map(|(_, s)| s.x[0]).collect()
    }

    #[test]
    fn frame_shapes_last_one_frame_kept_ones_until_replaced_by_key() {
        let mut store = ShapeStore::default();
        store
            .apply(drawing(
                "yellow",
                vec![shape("", false, 1.0), shape("zone", true, 2.0)],
            ))
            .unwrap();
        assert_eq!(xs(&store), vec![2.0, 1.0]);
        store.apply(drawing("yellow", vec![])).unwrap();
        assert_eq!(xs(&store), vec![2.0]);
        // The same key replaces the kept shape, kept or not.
        store
            .apply(drawing("yellow", vec![shape("zone", false, 3.0)]))
            .unwrap();
        assert_eq!(xs(&store), vec![3.0]);
        store.apply(drawing("yellow", vec![])).unwrap();
        assert!(store.is_empty());
        // Another source's shapes are its own.
        store
            .apply(drawing("blue", vec![shape("zone", true, 4.0)]))
            .unwrap();
        store
            .apply(drawing("yellow", vec![shape("zone", true, 5.0)]))
            .unwrap();
        assert_eq!(xs(&store), vec![4.0, 5.0]);
        let mut clear = drawing("blue", vec![]);
        clear.clear_kept = true;
        store.apply(clear).unwrap();
        assert_eq!(xs(&store), vec![5.0]);
    }

    #[test]
    fn unkeyed_kept_and_frame_shapes_mixed_in_one_drawing_go_each_their_way() {
        let mut store = ShapeStore::default();
        store
            .apply(drawing(
                "yellow",
                vec![
                    shape("", false, 1.0),
                    shape("", true, 2.0),
                    shape("", false, 3.0),
                    shape("", true, 4.0),
                ],
            ))
            .unwrap();
        assert_eq!(xs(&store), vec![2.0, 4.0, 1.0, 3.0]);
        store
            .apply(drawing("yellow", vec![shape("", false, 5.0)]))
            .unwrap();
        assert_eq!(xs(&store), vec![2.0, 4.0, 5.0]);
        store.apply(drawing("yellow", vec![])).unwrap();
        assert_eq!(xs(&store), vec![2.0, 4.0]);
    }

    #[test]
    fn a_bad_shape_refuses_its_drawing_and_names_it() {
        let mut store = ShapeStore::default();
        store
            .apply(drawing("yellow", vec![shape("a", true, 1.0)]))
            .unwrap();
        let mut nan = shape("", false, f32::NAN);
        let e = store
            .apply(drawing("yellow", vec![shape("", false, 0.0), nan.clone()]))
            .unwrap_err();
        assert!(e.to_string().contains("shape 1"), "{e}");
        nan.x = vec![0.0];
        nan.kind = 42;
        assert!(store.apply(drawing("yellow", vec![nan])).is_err());
        let mut cells = shape("", false, 0.0);
        cells.kind = DebugShape::CELLS;
        assert!(store.apply(drawing("yellow", vec![cells])).is_err());
        // What was there before stays.
        assert_eq!(xs(&store), vec![1.0]);
    }

    #[test]
    fn kept_shapes_and_sources_are_bounded() {
        let mut store = ShapeStore::default();
        let many: Vec<_> = (0..MAX_KEPT + 10)
            .map(|i| shape("", true, i as f32))
            .collect();
        store.apply(drawing("a", many)).unwrap();
        assert_eq!(store.len(), MAX_KEPT);
        assert_eq!(xs(&store)[0], 10.0);
        for i in 1..MAX_SOURCES {
            store.apply(drawing(&i.to_string(), vec![])).unwrap();
        }
        assert!(matches!(
            store.apply(drawing("one too many", vec![])),
            Err(ShapeError::TooManySources { .. })
        ));
    }
}
