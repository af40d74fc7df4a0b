//! Contact start and end messages for tissue touching tissue, like avian's
//! `CollisionStart` / `CollisionEnd`.

use bevy::prelude::*;

use crate::skeleton::BoneId;

use super::rig::HandRig;
use super::tissue::TissueBuild;

/// Two tissue meshes of a hand started touching this step: a node of one rests on the other.
/// Read with `MessageReader<TissueContactStarted>`.
///
/// ```
/// use bevy::prelude::*;
/// use bevy_hand::prelude::*;
///
/// // Which phalanxes meet as the hand closes (the palm pad has no bone).
/// fn meetings(mut started: MessageReader<TissueContactStarted>) {
///     for contact in started.read() {
///         info!("hand {}: {:?} meets {:?}", contact.hand, contact.bones[0], contact.bones[1]);
///     }
/// }
/// App::new().add_plugins((MinimalPlugins, HandPlugin::default())).add_systems(Update, meetings);
/// ```
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct TissueContactStarted {
    /// The hand.
    pub hand: Entity,
    /// The two [`SoftTissue`](super::SoftTissue) entities.
    pub tissue: [Entity; 2],
    /// The bones they ride on (`None` for the palm pad).
    pub bones: [Option<BoneId>; 2],
}

/// Two tissue meshes of a hand that touched stopped touching this step.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct TissueContactEnded {
    /// The hand.
    pub hand: Entity,
    /// The two [`SoftTissue`](super::SoftTissue) entities.
    pub tissue: [Entity; 2],
    /// The bones they ride on (`None` for the palm pad).
    pub bones: [Option<BoneId>; 2],
}

/// After the tissue stage: compares each hand's touching pairs with the last step's and
/// writes the differences. Both lists are sorted, so one merge walk finds them.
pub(crate) fn report_contacts(
    mut hands: Query<(Entity, &HandRig, &mut TissueBuild)>,
    mut started: MessageWriter<TissueContactStarted>,
    mut ended: MessageWriter<TissueContactEnded>,
) {
    for (hand, rig, mut built) in &mut hands {
        let Some(tissue) = &rig.sim.tissue else {
            continue;
        };
        let now = tissue.collision.touching_pairs();
        let built = &mut *built;
        if built.touching == now {
            continue;
        }
        let side = |(a, b): (usize, usize)| {
            let entity = |i: usize| built.entities.get(i).map_or(Entity::PLACEHOLDER, |e| e.0);
            let bone = |i: usize| tissue.parts.get(i).and_then(|p| p.id);
            ([entity(a), entity(b)], [bone(a), bone(b)])
        };
        let (mut i, mut j) = (0, 0);
        loop {
            // (pair, whether it started) for the next difference of the two sorted lists.
            let (pair, starts) = match (built.touching.get(i), now.get(j)) {
                (Some(o), Some(n)) if o == n => {
                    i += 1;
                    j += 1;
                    continue;
                }
                (Some(o), Some(n)) if n < o => (*n, true),
                (Some(o), _) => (*o, false),
                (None, Some(n)) => (*n, true),
                (None, None) => break,
            };
            let (tissue, bones) = side(pair);
            if starts {
                started.write(TissueContactStarted {
                    hand,
                    tissue,
                    bones,
                });
                j += 1;
            } else {
                ended.write(TissueContactEnded {
                    hand,
                    tissue,
                    bones,
                });
                i += 1;
            }
        }
        built.touching.clear();
        built.touching.extend_from_slice(now);
    }
}
