//! A broad phase that tests every pair of bounding boxes.
//!
//! rapier's default broad phase (multi-layer sweep-and-prune over 1 m
//! regions) is built for large worlds. A Panda scene has about fifteen
//! colliders, and its moving links straddle the region boundaries at the
//! origin, so keeping the regions up to date cost about 9% of a physics
//! step. Testing the ~100 pairs directly costs far less, and rapier
//! exposes the [`BroadPhase`] trait for exactly this kind of replacement.
//! No crate offers one; this is the whole of it.
//!
//! Bit-for-bit reproducible resets need a deterministic order of pair
//! events, so everything here is indexed by collider handle and ordered,
//! never hashed.

use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::prelude::*;

/// All-pairs broad phase for scenes of a few dozen colliders.
#[derive(Default)]
pub struct AllPairs {
    /// Each live collider's loosened box and collision groups, by handle
    /// index.
    boxes: Vec<Option<(ColliderHandle, Aabb, InteractionGroups)>>,
    /// Whether the pair (i, j), i < j, has been reported to the narrow
    /// phase and not removed since: row i, column j of a square matrix
    /// as wide as `boxes`.
    paired: Vec<bool>,
}

impl AllPairs {
    /// An empty broad phase.
    pub fn new() -> Self {
        Self::default()
    }

    fn width(&self) -> usize {
        self.boxes.len()
    }

    /// Make room for handle index `i`, keeping the known pairs.
    fn grow_to(&mut self, i: usize) {
        let (old, new) = (self.width(), i + 1);
        if new <= old {
            return;
        }
        let mut paired = vec![false; new * new];
        for r in 0..old {
            paired[r * new..r * new + old].copy_from_slice(&self.paired[r * old..(r + 1) * old]);
        }
        self.paired = paired;
        self.boxes.resize(new, None);
    }
}

fn index(h: ColliderHandle) -> u32 {
    h.into_raw_parts().0
}

impl BroadPhase for AllPairs {
    fn update(
        &mut self,
        _dt: Real,
        prediction_distance: Real,
        colliders: &mut ColliderSet,
        _bodies: &RigidBodySet,
        modified_colliders: &[ColliderHandle],
        removed_colliders: &[ColliderHandle],
        events: &mut Vec<BroadPhasePairEvent>,
    ) {
        // The narrow phase drops a removed collider's pairs itself.
        for h in removed_colliders {
            let (i, n) = (index(*h) as usize, self.width());
            if i < n {
                self.boxes[i] = None;
                for j in 0..n {
                    self.paired[i * n + j] = false;
                    self.paired[j * n + i] = false;
                }
            }
        }

        let mut moved = Vec::with_capacity(modified_colliders.len());
        for h in modified_colliders {
            let Some(co) = colliders.get(*h) else {
                continue;
            };
            if !co.is_enabled() {
                continue;
            }
            // Half the prediction distance on each box, as rapier's own
            // broad phase does, so boxes within the distance overlap.
            let aabb = co.compute_collision_aabb(prediction_distance / 2.0);
            let finite = aabb
                .mins
                .iter()
                .chain(aabb.maxs.iter())
                .all(|x| x.is_finite());
            if !finite {
                // A body that blew up; the env reports the divergence.
                continue;
            }
            let i = index(*h) as usize;
            self.grow_to(i);
            self.boxes[i] = Some((*h, aabb, co.collision_groups()));
            moved.push(i);
        }

        let n = self.width();
        for &i in &moved {
            let Some((hi, bi, gi)) = self.boxes[i] else {
                continue;
            };
            for (j, slot) in self.boxes.iter().enumerate() {
                let Some((hj, bj, gj)) = slot else { continue };
                if i == j {
                    continue;
                }
                let cell = i.min(j) * n + i.max(j);
                // Pairs whose groups exclude each other never reach the
                // narrow phase, which would only drop them again.
                let overlap = gi.test(*gj) && bi.intersects(bj);
                if overlap != self.paired[cell] {
                    self.paired[cell] = overlap;
                    let pair = ColliderPair::new(hi, *hj);
                    events.push(if overlap {
                        BroadPhasePairEvent::AddPair(pair)
                    } else {
                        BroadPhasePairEvent::DeletePair(pair)
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ball_at(bodies: &mut RigidBodySet, colliders: &mut ColliderSet, x: f32) -> ColliderHandle {
        let b = bodies.insert(RigidBodyBuilder::dynamic().translation(vector![x, 0.0, 0.0]));
        colliders.insert_with_parent(ColliderBuilder::ball(0.5), b, bodies)
    }

    /// The events of one update in which `moved` moved.
    fn update(
        bp: &mut AllPairs,
        colliders: &mut ColliderSet,
        bodies: &RigidBodySet,
        moved: &[ColliderHandle],
    ) -> Vec<BroadPhasePairEvent> {
        let mut events = Vec::new();
        bp.update(0.01, 0.0, colliders, bodies, moved, &[], &mut events);
        events
    }

    #[test]
    fn pairs_are_added_once_and_deleted_when_boxes_part() {
        let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
        let a = ball_at(&mut bodies, &mut colliders, 0.0);
        let b = ball_at(&mut bodies, &mut colliders, 0.9);
        let far = ball_at(&mut bodies, &mut colliders, 5.0);
        let mut bp = AllPairs::new();
        let events = update(&mut bp, &mut colliders, &bodies, &[a, b, far]);
        assert_eq!(events.len(), 1, "only a and b overlap");
        assert!(
            matches!(events[0], BroadPhasePairEvent::AddPair(p) if p.collider1 == a && p.collider2 == b)
        );

        let events = update(&mut bp, &mut colliders, &bodies, &[a, b]);
        assert!(events.is_empty(), "no repeated events");

        let body = colliders[b].parent().unwrap();
        bodies[body].set_translation(vector![3.0, 0.0, 0.0], true);
        let pos = *bodies[body].position();
        colliders[b].set_position(pos);
        let events = update(&mut bp, &mut colliders, &bodies, &[b]);
        assert_eq!(events.len(), 1);
        assert!(matches!(events[0], BroadPhasePairEvent::DeletePair(_)));
    }

    #[test]
    fn pairs_whose_groups_exclude_each_other_are_not_reported() {
        let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
        let robot = InteractionGroups::new(Group::GROUP_1, Group::ALL.difference(Group::GROUP_1));
        let a = ball_at(&mut bodies, &mut colliders, 0.0);
        let b = ball_at(&mut bodies, &mut colliders, 0.5);
        let c = ball_at(&mut bodies, &mut colliders, 0.9);
        colliders[a].set_collision_groups(robot);
        colliders[b].set_collision_groups(robot);
        let mut bp = AllPairs::new();
        let events = update(&mut bp, &mut colliders, &bodies, &[a, b, c]);
        let pairs: Vec<_> = events
            .iter()
            .map(|e| match e {
                BroadPhasePairEvent::AddPair(p) => (p.collider1, p.collider2),
                BroadPhasePairEvent::DeletePair(_) => panic!("nothing to delete"),
            })
            .collect();
        assert_eq!(pairs, vec![(a, c), (b, c)], "a and b are both robot");
    }
}
