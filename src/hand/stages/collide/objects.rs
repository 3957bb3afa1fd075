//! Objects the hand touches (paper §Collision Detection with Other
//! Objects): balls, tables and capsules, by id.

use glam::Vec3;

use super::Collisions;
use crate::geom::sdf::Shape;
use crate::hand::error::HandError;

/// An object with its id.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Object {
    /// Its id (unique in its hand, never reused).
    pub id: u32,
    /// Its shape and place.
    pub shape: Shape,
}

/// A shape with every number finite and in range (a plane's normal made
/// unit), or the error naming what is wrong.
pub fn checked(shape: Shape) -> Result<Shape, HandError> {
    let finite = |v: Vec3, what: &str| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(HandError::NotFinite(format!("{what} {v}")))
        }
    };
    let radius_ok = |r: f32| {
        if !r.is_finite() {
            Err(HandError::NotFinite(format!("radius {r}")))
        } else if !(r > 0.0 && r <= 100.0) {
            Err(HandError::InvalidArgument(format!(
                "radius {r} m: it must be in (0, 100]"
            )))
        } else {
            Ok(())
        }
    };
    match shape {
        Shape::Sphere { center, radius } => {
            finite(center, "sphere centre")?;
            radius_ok(radius)?;
            Ok(shape)
        }
        Shape::Plane { point, normal } => {
            finite(point, "plane point")?;
            finite(normal, "plane normal")?;
            let l = normal.length();
            if l < 1e-9 {
                return Err(HandError::InvalidArgument(
                    "plane normal has zero length".into(),
                ));
            }
            Ok(Shape::Plane {
                point,
                normal: normal / l,
            })
        }
        Shape::Capsule { a, b, radius } => {
            finite(a, "capsule end")?;
            finite(b, "capsule end")?;
            radius_ok(radius)?;
            Ok(shape)
        }
    }
}

impl Collisions {
    /// Adds an object; returns its id.
    pub fn add_object(&mut self, shape: Shape) -> Result<u32, HandError> {
        let shape = checked(shape)?;
        let id = self.next_id;
        self.next_id += 1;
        self.objects.push(Object { id, shape });
        Ok(id)
    }

    /// The object with this id.
    pub fn object(&self, id: u32) -> Result<&Object, HandError> {
        self.objects
            .iter()
            .find(|o| o.id == id)
            .ok_or_else(|| self.no_object(id))
    }

    fn object_mut(&mut self, id: u32) -> Result<&mut Object, HandError> {
        match self.objects.iter().position(|o| o.id == id) {
            Some(k) => Ok(&mut self.objects[k]),
            None => Err(self.no_object(id)),
        }
    }

    /// The error for an id that is not there, listing those that are.
    fn no_object(&self, id: u32) -> HandError {
        let known: Vec<String> = self.objects.iter().map(|o| o.id.to_string()).collect();
        HandError::InvalidArgument(if known.is_empty() {
            format!("no object has id {id}: there are no objects")
        } else {
            format!(
                "no object has id {id}; the objects are {}",
                known.join(", ")
            )
        })
    }

    /// Replaces an object's shape (keeping its id).
    pub fn set_object(&mut self, id: u32, shape: Shape) -> Result<(), HandError> {
        let shape = checked(shape)?;
        self.object_mut(id)?.shape = shape;
        Ok(())
    }

    /// Moves an object: a sphere's centre, a plane's point or a capsule's
    /// midpoint goes to `to`.
    pub fn move_object(&mut self, id: u32, to: Vec3) -> Result<(), HandError> {
        if !to.is_finite() {
            return Err(HandError::NotFinite(format!("object position {to}")));
        }
        let o = self.object_mut(id)?;
        o.shape = o.shape.translated(to);
        Ok(())
    }

    /// Removes every object.
    pub fn clear_objects(&mut self) {
        self.objects.clear();
    }

    /// Moves `other`'s objects into this model (after a rebuild).
    pub fn take_objects(&mut self, other: &mut Collisions) {
        self.objects = std::mem::take(&mut other.objects);
        self.next_id = other.next_id;
    }

    /// Removes an object.
    pub fn remove_object(&mut self, id: u32) -> Result<(), HandError> {
        self.object_mut(id)?;
        self.objects.retain(|o| o.id != id);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_shapes_are_refused() {
        assert!(checked(Shape::Sphere {
            center: Vec3::NAN,
            radius: 1.0
        })
        .is_err());
        assert!(checked(Shape::Sphere {
            center: Vec3::ZERO,
            radius: -1.0
        })
        .is_err());
        assert!(checked(Shape::Plane {
            point: Vec3::ZERO,
            normal: Vec3::ZERO
        })
        .is_err());
        let p = checked(Shape::Plane {
            point: Vec3::ZERO,
            normal: Vec3::new(0.0, 2.0, 0.0),
        })
        .unwrap();
        assert_eq!(
            p,
            Shape::Plane {
                point: Vec3::ZERO,
                normal: Vec3::Y
            }
        );
    }
}
