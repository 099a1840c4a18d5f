//! The ground's colliders, and the contact hook that makes a downhill slope's edge convex.
//!
//! Every terrain's flat start is the same half-space as flat ground, inserted before the robot
//! (see `Biped::new`), so that a run on any terrain is the flat-ground run, bit for bit, until
//! the robot meets the slope or an obstacle. Uphill, the ground is the union of that half-space
//! and the slope's (the slope's lies below the flat one before the slope starts). Downhill the
//! ground is their intersection, which a set of colliders cannot express: there each half-space
//! keeps only the contacts on its own side of the edge ([`GroundHooks`]).

use crate::terrain::Terrain;
use rapier2d::math::Pose as Iso;
use rapier2d::prelude::*;

/// Where along x a ground collider is the surface; contacts elsewhere are dropped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Span {
    /// Everywhere (no hook).
    All,
    /// Up to and including x.
    Before(Real),
    /// Beyond x.
    After(Real),
}

impl Span {
    /// Whether the surface of this part is the ground at `x`.
    pub(crate) fn holds(self, x: Real) -> bool {
        match self {
            Span::All => true,
            Span::Before(e) => x <= e,
            Span::After(e) => x > e,
        }
    }
}

/// The ground's colliders in insertion order, each with the span where it is the surface; the
/// first is the flat half-space under the launch. All are solid (a foot that sinks through a
/// zero-thickness polyline would meet its far side).
pub(crate) fn ground_colliders(terrain: &Terrain) -> Vec<(ColliderBuilder, Span)> {
    let flat = || ColliderBuilder::halfspace(rapier2d::na::Unit::new_unchecked(Vector::Y));
    if terrain.slope_deg == 0.0 {
        return vec![(flat(), Span::All)];
    }
    let start = terrain.slope_start;
    let a = terrain.slope_deg.to_radians();
    let slope = flat().position(Iso::new(Vector::new(start as Real, 0.0), a as Real));
    if a > 0.0 {
        vec![(flat(), Span::All), (slope, Span::All)]
    } else {
        let edge = start as Real;
        vec![
            (
                flat().active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS),
                Span::Before(edge),
            ),
            (
                slope.active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS),
                Span::After(edge),
            ),
        ]
    }
}

/// The contact hook of the ground: every hooked ground collider keeps only the solver contacts
/// whose point lies in its span.
#[derive(Debug, Default, Clone)]
pub(crate) struct GroundHooks {
    spans: Vec<(ColliderHandle, Span)>,
}

impl GroundHooks {
    /// Registers a ground collider; colliders with `Span::All` need no hook.
    pub(crate) fn add(&mut self, collider: ColliderHandle, span: Span) {
        if span != Span::All {
            self.spans.push((collider, span));
        }
    }

    fn span_of(&self, c: ColliderHandle) -> Option<Span> {
        self.spans.iter().find(|(h, _)| *h == c).map(|&(_, s)| s)
    }
}

impl PhysicsHooks for GroundHooks {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let (span, ground_is_first) = match (
            self.span_of(context.collider1),
            self.span_of(context.collider2),
        ) {
            (Some(s), _) => (s, true),
            (None, Some(s)) => (s, false),
            (None, None) => return,
        };
        if let Some(m) = context.rigid_mut() {
            // Inside the hook the anchors are world-space points.
            m.solver_contacts.retain(|sc| {
                let p = if ground_is_first {
                    sc.anchor1
                } else {
                    sc.anchor2
                };
                span.holds(p.x)
            });
        }
    }
}

/// The normal impulse of a contact pair's solved contacts this step: its magnitude and its
/// vector along each manifold's normal. Only the points the solver saw count: a manifold point
/// that the hook dropped keeps the impulse it carried over from the step it was last solved,
/// and would read as a force that is not there.
pub(crate) fn solved_normal_impulse(pair: &ContactPair) -> (f64, [f64; 2]) {
    // Summed in `Real` in rapier's own order, so that a pair without dropped points reads
    // exactly what `ContactPair::total_impulse_magnitude` and `total_impulse` would.
    let (mut sum, mut v): (Real, Vector) = (0.0, Vector::ZERO);
    for m in pair.solver_manifolds() {
        let solved = m
            .points
            .iter()
            .enumerate()
            .filter(|(i, _)| {
                m.data
                    .solver_contacts
                    .iter()
                    .any(|sc| sc.contact_indices()[0] as usize == *i)
            })
            .fold(Real::default(), |a, (_, pt)| a + pt.data.impulse);
        sum += solved;
        v += solved * m.data.normal;
    }
    (sum as f64, [v.x as f64, v.y as f64])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `p` is inside the ground that `ground_colliders` builds for `terrain`.
    fn in_ground(terrain: &Terrain, p: [f64; 2]) -> bool {
        ground_colliders(terrain).into_iter().any(|(b, span)| {
            let c = b.build();
            let q = Vector::new(p[0] as Real, p[1] as Real);
            span.holds(q.x) && c.shape().contains_point(c.position(), q)
        })
    }

    #[test]
    fn ground_surface_is_the_terrain_height_on_every_slope() {
        for deg in [-10.0, -5.0, -1.0, 0.0, 1.0, 5.0, 10.0] {
            let t: Terrain = format!("slope:{deg}:1").parse().unwrap();
            for x in [-3.0, 0.0, 0.9, 1.1, 2.0, 10.0, 40.0, 400.0] {
                let h = t.height_at(x);
                assert!(
                    in_ground(&t, [x, h - 0.001]),
                    "{deg} deg: x {x} below surface"
                );
                assert!(
                    !in_ground(&t, [x, h + 0.001]),
                    "{deg} deg: x {x} above surface"
                );
            }
        }
    }

    #[test]
    fn every_terrain_starts_with_the_flat_ground_half_space() {
        let flat = ground_colliders(&Terrain::flat()).remove(0).0.build();
        for t in [
            "slope:5",
            "slope:-5",
            "obstacle:1.5",
            "slope:-3:2+obstacle:4",
        ] {
            let t: Terrain = t.parse().unwrap();
            let first = ground_colliders(&t).remove(0).0.build();
            assert!(first.shape().as_halfspace().is_some(), "{t}");
            assert_eq!(first.position(), flat.position(), "{t}");
        }
    }

    /// Drops a 0.2 m × 0.04 m box (1 kg) at `x` just above `terrain` and lets it settle for
    /// 1 s: its final height and the ground's normal force on it, as the sensors read it.
    fn settle_box(terrain: &Terrain, x: f64) -> (f64, f64) {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let ground = bodies.insert(RigidBodyBuilder::fixed());
        let mut hooks = GroundHooks::default();
        for (c, span) in ground_colliders(terrain) {
            let h = colliders.insert_with_parent(c.friction(0.9), ground, &mut bodies);
            hooks.add(h, span);
        }
        let a = terrain.angle_at(x) as Real;
        let y = terrain.height_at(x) as Real + 0.03;
        let body = bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(Iso::new(Vector::new(x as Real, y), a))
                .can_sleep(false),
        );
        let block = colliders.insert_with_parent(
            ColliderBuilder::cuboid(0.1, 0.02).mass(1.0).friction(0.9),
            body,
            &mut bodies,
        );
        let (mut pipeline, mut islands) = (PhysicsPipeline::new(), IslandManager::new());
        let (mut broad, mut narrow) = (BroadPhaseBvh::new(), NarrowPhase::new());
        let (mut impulse_joints, mut multibody_joints) =
            (ImpulseJointSet::new(), MultibodyJointSet::new());
        let (mut soft, mut ccd) = (SoftBodySet::new(), CCDSolver::new());
        let params = IntegrationParameters {
            dt: 0.001,
            ..IntegrationParameters::default()
        };
        for _ in 0..1000 {
            pipeline.step(
                Vector::new(0.0, -9.81),
                &params,
                &mut islands,
                &mut broad,
                &mut narrow,
                &mut bodies,
                &mut colliders,
                &mut impulse_joints,
                &mut multibody_joints,
                &mut soft,
                &mut ccd,
                &hooks,
                &(),
            );
        }
        let force: f64 = narrow
            .contact_pairs_with(block)
            .map(|p| solved_normal_impulse(p).0)
            .sum::<f64>()
            / 0.001;
        (bodies[body].translation().y as f64, force)
    }

    #[test]
    fn a_downhill_edge_is_convex_and_its_sides_carry_the_load() {
        let t: Terrain = "slope:-10:1".parse().unwrap();
        let weight = 9.81;
        // Before the edge, on the flat ground; beyond it, down on the slope (without the hook
        // the flat half-space would hold it at y = 0 above the slope).
        for x in [0.5, 1.5, 3.0] {
            let (y, force) = settle_box(&t, x);
            let surface = t.height_at(x);
            assert!(
                (y - surface - 0.02).abs() < 0.01,
                "x {x}: box at {y}, surface at {surface}"
            );
            let normal = weight * t.angle_at(x).cos();
            assert!(
                (force - normal).abs() < 0.2 * normal,
                "x {x}: contact force {force} N, weight's normal part {normal} N"
            );
        }
    }
}
