//! The learning method of the paper (sections 3 and 4): kernels, the model learner, infinite
//! horizon REPS and the weighted multi-GP policy, with its policy file. Pure computation: no
//! LCM, no engine.

pub mod advantage;
mod bandit;
pub mod base;
pub mod fastmath;
pub mod kernel;

pub use kernel::{DimKind, Kernel, KernelDim};
pub mod error;
pub mod gp;
mod gp_compact;
mod gp_eval;
pub mod linear;
pub mod lstd;

pub use error::LearnError;
pub use gp::{GpData, LinearPrior, WeightedGp};
pub mod model;
pub mod reps;
mod reward_weights;

pub use model::TransitionModel;
pub use reps::{RepsConfig, RepsProblem, RepsSolution};
pub mod policy;
pub mod policy_file;

pub use base::{BaseController, BrakingBase, BrakingLaw, LinearBase};
pub use policy::{MultiGpPolicy, PolicyEvaluator, PolicyMetadata, SharedEvaluator, SupportRecord};
pub mod hyper;
pub mod iteration;

pub use iteration::{
    reps_iteration, IterationConfig, IterationOutput, Samples, SupportMethod, Weighting,
};
pub mod presets;
pub mod rollout;
pub mod samples;
mod support_set;
