//! The face for other tools: binary glTF 2.0 with a morph target per
//! muscle or per ARKit blendshape ([`gltf`], [`arkit_basis`]), a posed
//! OBJ ([`obj`]), and a timeline's ARKit weights spliced into someone
//! else's avatar ([`avatar`]).

pub mod arkit_basis;
pub mod avatar;
pub mod gltf;
pub mod gltf_rig;
pub mod obj;
