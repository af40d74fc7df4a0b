//! The contact reaction stage: what the tissue's contacts and the bones' barriers put on the
//! joints, relaxed into the load the next equilibrium balances ([`relaxation`](super::relaxation)).

use glam::DVec3;

use crate::contact::{BONE_STICK_STIFFNESS, BoneSite};
use crate::skeleton::{BARRIER_STIFFNESS, BoneId, digit_angles};
use crate::tissue::TissueSystem;

use super::HandSimulation;
use super::reaction::{BoneReaction, TissueView, add_bone_reactions, gather_contact_loads};
use super::relaxation::CouplingRelaxation;

impl HandSimulation {
    /// Stage 4: the contacts' reaction on the joints, gathered into [`loads`](Self::loads) for
    /// the next equilibrium if the [`reaction`](super::HandOptions::reaction) is on, and how far it is from
    /// the torque the last one balanced ([`reaction_residual`](super::StepReport::reaction_residual)). The
    /// bones' own pushes on the objects (the barriers) are added to the objects' loads first.
    pub fn contact_reaction(&mut self) {
        let mut tissue = self.tissue.take();
        self.react(tissue.as_mut(), None, 0);
        self.tissue = tissue;
    }

    /// [`contact_reaction`](Self::contact_reaction) from `tissue`: the hand's own, or (with a
    /// `view` of its parts) a system it shares with other hands, among which it is `hand`.
    pub(super) fn react(
        &mut self,
        tissue: Option<&mut TissueSystem>,
        view: Option<&TissueView>,
        hand: u8,
    ) {
        self.coupling.bone_reactions.clear();
        let mut tissue = tissue.filter(|_| self.options.reaction);
        if let Some(tissue) = tissue.as_deref_mut() {
            // The bones' push on the objects at the angles this step solved, before the loads
            // are measured afresh; each push carries its friction, whose reaction the bone
            // feels in the next equilibrium.
            // Model-frame (right-hand) vectors and points into the tissue's frame: the hand
            // frame, mirrored for a left hand, then the world's for a hand in one.
            let from_hand = view.and_then(|v| v.to_hand).map(|h| h.inverse());
            let side = self.model.side;
            let turn = |v: DVec3| {
                let v = side.mirror(v);
                from_hand.map_or(v, |f| f.rotation * v)
            };
            let place = |p: DVec3| {
                let p = side.mirror(p);
                from_hand.map_or(p, |f| f.transform_point(p))
            };
            // And back, for the friction the bone feels.
            let back = |v: DVec3| side.mirror(from_hand.map_or(v, |f| f.rotation.inverse() * v));
            for (d, (digit, load)) in self.model.digits.iter().zip(&self.loads).enumerate() {
                for push in load.barrier_forces(&digit_angles(digit, &self.angles)) {
                    if push.push <= 0.0 {
                        continue;
                    }
                    let k = push.object;
                    let at = place(push.point);
                    let bone = BoneId::Phalanx(digit.digit, push.site.0);
                    tissue.add_object_load(k, bone, turn(push.force), at, BARRIER_STIFFNESS);
                    let site = BoneSite {
                        hand,
                        digit: digit.digit.index() as u8,
                        segment: push.site.0 as u8,
                        sample: push.site.1 as u8,
                    };
                    let surface = (place(push.surface), turn(push.normal));
                    let friction = tissue.add_bone_push(k, site, surface, push.push);
                    if friction != DVec3::ZERO {
                        self.coupling.bone_reactions.push(BoneReaction {
                            digit: d,
                            segment: push.site.0,
                            point: push.surface,
                            force: -back(friction),
                            stiffness: BONE_STICK_STIFFNESS,
                        });
                    }
                }
            }
        }
        self.push_external_reactions();
        let Some(tissue) = tissue else {
            // Off, nothing is gathered: the step is the paper's, bit for bit.
            self.loads.clear();
            self.coupling.measured.clear();
            self.report.reaction_residual = 0.0;
            return;
        };
        if tissue.last_step_rested()
            && !self.coupling.external_changed
            && self.coupling.measured.len() == self.model.digits.len()
        {
            // Nothing moved: the tissue would measure the same loads at the same angles.
            return;
        }
        gather_contact_loads(
            &self.model,
            tissue,
            view.unwrap_or(&TissueView::whole(tissue, &self.poses)),
            &self.angles,
            &mut self.coupling.scratch,
            &mut self.coupling.measured,
        );
        add_bone_reactions(
            &self.coupling.scratch,
            &self.coupling.bone_reactions,
            &mut self.coupling.measured,
        );
        self.coupling.external_changed = false;
        let mut residual: f64 = 0.0;
        for (k, load) in self.coupling.measured.iter().enumerate() {
            let balanced = self.coupling.balanced.get(k).copied().unwrap_or_default();
            for (measured, used) in load.torque.iter().zip(balanced) {
                residual = residual.max((measured - used).abs());
            }
        }
        self.report.reaction_residual = residual;
        // Each digit's load moves toward its measurement by its relaxation factor.
        if self.loads.len() != self.coupling.measured.len() {
            self.loads.clone_from(&self.coupling.measured);
            self.coupling.relaxation.clear();
            self.coupling
                .relaxation
                .resize(self.loads.len(), CouplingRelaxation::default());
        } else {
            for ((load, measured), relaxation) in self
                .loads
                .iter_mut()
                .zip(&self.coupling.measured)
                .zip(&mut self.coupling.relaxation)
            {
                relaxation.update(load, measured);
            }
        }
    }
}
