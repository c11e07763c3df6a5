//! The VRM extensions' JSON: `VRMC_vrm` 1.0 (an avatar: its meta, the
//! humanoid bones, the look-at and the expressions) and
//! `VRMC_vrm_animation` 1.0 (an animation any VRM 1.0 avatar plays), with
//! the specifications' names; only the properties fuzzyface writes.

use std::collections::BTreeMap;

use serde::Serialize;

/// The top-level `extensions` of a glTF document.
#[derive(Serialize, Default)]
pub struct Extensions {
    #[serde(rename = "VRMC_vrm", skip_serializing_if = "Option::is_none")]
    pub vrm: Option<Vrm>,
    #[serde(rename = "VRMC_vrm_animation", skip_serializing_if = "Option::is_none")]
    pub animation: Option<VrmAnimation>,
}

#[derive(Serialize)]
pub struct Vrm {
    #[serde(rename = "specVersion")]
    pub spec_version: &'static str,
    pub meta: Meta,
    pub humanoid: Humanoid,
    #[serde(rename = "lookAt")]
    pub look_at: LookAt,
    pub expressions: Expressions,
}

#[derive(Serialize)]
pub struct Meta {
    pub name: &'static str,
    pub version: &'static str,
    pub authors: Vec<&'static str>,
    #[serde(rename = "licenseUrl")]
    pub license_url: &'static str,
    #[serde(rename = "avatarPermission")]
    pub avatar_permission: &'static str,
    #[serde(rename = "commercialUsage")]
    pub commercial_usage: &'static str,
    #[serde(rename = "creditNotation")]
    pub credit_notation: &'static str,
    #[serde(rename = "allowRedistribution")]
    pub allow_redistribution: bool,
    pub modification: &'static str,
}

#[derive(Serialize)]
pub struct Humanoid {
    #[serde(rename = "humanBones")]
    pub human_bones: BTreeMap<&'static str, NodeRef>,
}

#[derive(Serialize)]
pub struct NodeRef {
    pub node: usize,
}

#[derive(Serialize)]
pub struct LookAt {
    #[serde(rename = "offsetFromHeadBone")]
    pub offset_from_head_bone: [f64; 3],
    #[serde(rename = "type")]
    pub kind: &'static str,
    #[serde(rename = "rangeMapHorizontalInner")]
    pub horizontal_inner: RangeMap,
    #[serde(rename = "rangeMapHorizontalOuter")]
    pub horizontal_outer: RangeMap,
    #[serde(rename = "rangeMapVerticalDown")]
    pub vertical_down: RangeMap,
    #[serde(rename = "rangeMapVerticalUp")]
    pub vertical_up: RangeMap,
}

#[derive(Serialize, Clone, Copy)]
pub struct RangeMap {
    #[serde(rename = "inputMaxValue")]
    pub input_max_value: f64,
    #[serde(rename = "outputScale")]
    pub output_scale: f64,
}

#[derive(Serialize)]
pub struct Expressions {
    pub preset: BTreeMap<&'static str, Expression>,
    pub custom: BTreeMap<String, Expression>,
}

#[derive(Serialize)]
pub struct Expression {
    #[serde(rename = "morphTargetBinds")]
    pub morph_target_binds: Vec<MorphTargetBind>,
    #[serde(rename = "isBinary")]
    pub is_binary: bool,
}

#[derive(Serialize, Clone)]
pub struct MorphTargetBind {
    pub node: usize,
    pub index: usize,
    pub weight: f64,
}

#[derive(Serialize)]
pub struct VrmAnimation {
    #[serde(rename = "specVersion")]
    pub spec_version: &'static str,
    pub humanoid: Humanoid,
    pub expressions: AnimationExpressions,
    #[serde(rename = "lookAt", skip_serializing_if = "Option::is_none")]
    pub look_at: Option<NodeRef>,
}

#[derive(Serialize)]
pub struct AnimationExpressions {
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub preset: BTreeMap<&'static str, NodeRef>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub custom: BTreeMap<String, NodeRef>,
}
