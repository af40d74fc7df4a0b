//! The bone structure: forward kinematics, the tendon-to-torque map, the quasi-static
//! equilibrium solver and force transitions (paper §2); the inverse (joint angles in, tendon
//! forces out), the wrist, named poses, and thumb opposition (the pad-to-pad pose of a pinch and the
//! forces of its grip). Plain Rust, no ECS.
//!
//! ```
//! use bevy_hand::anatomy::{Digit, DofKind, HandModel};
//! use bevy_hand::skeleton::{AngleTable, Preset, SolverOptions, solve_hand};
//!
//! // The joint angles (rad) a fist's tendon forces (N) hold, each within its limits.
//! let model = HandModel::generic();
//! let fist = solve_hand(&model, &Preset::Fist.forces(), &AngleTable::default(), &SolverOptions::default());
//! assert!(fist.converged);
//! let pip = fist.angles[Digit::Index.index()][DofKind::Pip.index()];
//! assert!(pip > 1.0, "the index PIP flexes: {pip} rad");
//! ```

mod contact_load;
mod equilibrium;
mod interpolate;
mod inverse;
mod kinematics;
mod least_effort;
mod opposition;
mod poses;
mod presets;
mod tables;
mod transition;
mod wrist;

pub use contact_load::{BARRIER_STIFFNESS, Barrier, BarrierPush, DigitLoad, MAX_BARRIERS};
pub use equilibrium::{
    DigitSolution, HandSolution, SolverOptions, solve_digit, solve_hand, solve_loaded_digit,
    solve_loaded_hand,
};
pub use interpolate::{interpolate_poses, parent_index};
pub use inverse::{TargetAngles, TargetError, TargetForces, TargetTransition, forces_for_targets};
pub use kinematics::{
    BoneId, BonePose, DigitKinematics, MAX_DOFS, MAX_PHALANGES, bone_layout, digit_angles,
    digit_kinematics, dof_local_axis, fixed_bone_pose, frame_rotation, local_axis, metacarpal_pose,
    pose_hand, pose_hand_at, pose_of, posed_box, wrist_rotation,
};
pub use opposition::{
    Opposition, OppositionGoal, OppositionSite, PINCH_ROLL, opposition, opposition_at, pad,
    pulp_point, site, site_segment,
};
pub(crate) use opposition::{
    PAD_ALONG, PULP_CENTRE, PULP_HALF_HEIGHT, PULP_HALF_LENGTH, SIDE_DEPTH,
};
pub use poses::{NamedPose, PoseError, PoseLibrary};
pub use presets::Preset;
pub use tables::{
    AngleTable, ForceError, ForceTable, WristAngles, WristForces, lerp_forces, validate_forces,
};
pub use transition::ForceTransition;
pub use wrist::{
    WristSolution, WristTargetForces, palm_pose, solve_wrist, validate_wrist_forces,
    wrist_forces_for_targets,
};
