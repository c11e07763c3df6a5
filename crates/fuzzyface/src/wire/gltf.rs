//! The glTF 2.0 JSON chunk that `export --format glb` and `/api/export`
//! write (the glTF 2.0 specification's names; only the properties the
//! face uses). Floats are `f64` so that they print as the `f32` values'
//! exact decimal expansions, the same as every other JSON number the
//! program writes.

use serde::Serialize;

/// The whole document, in the order its keys are written.
#[derive(Serialize)]
pub struct Document {
    #[serde(rename = "extensionsUsed", skip_serializing_if = "Vec::is_empty")]
    pub extensions_used: Vec<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extensions: Option<super::vrm::Extensions>,
    pub asset: Asset,
    pub scene: usize,
    pub scenes: Vec<SceneJson>,
    pub nodes: Vec<Node>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub skins: Vec<Skin>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub materials: Vec<Material>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<Mesh>,
    pub extras: DocumentExtras,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub animations: Vec<Animation>,
    pub buffers: Vec<Buffer>,
    #[serde(rename = "bufferViews")]
    pub buffer_views: Vec<BufferView>,
    pub accessors: Vec<Accessor>,
}

impl Document {
    /// The JSON chunk's text.
    pub fn text(&self) -> String {
        serde_json::to_string(self).expect("the glTF document serializes")
    }
}

#[derive(Serialize)]
pub struct Asset {
    pub version: &'static str,
    pub generator: &'static str,
}

#[derive(Serialize)]
pub struct SceneJson {
    pub name: &'static str,
    pub nodes: Vec<usize>,
}

#[derive(Serialize, Default)]
pub struct Node {
    pub name: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skin: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub children: Option<Vec<usize>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub translation: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotation: Option<[f64; 4]>,
}

#[derive(Serialize)]
pub struct Skin {
    pub name: &'static str,
    pub joints: Vec<usize>,
    pub skeleton: usize,
    #[serde(rename = "inverseBindMatrices")]
    pub inverse_bind_matrices: usize,
}

#[derive(Serialize)]
pub struct Material {
    pub name: &'static str,
    #[serde(rename = "pbrMetallicRoughness")]
    pub pbr: Pbr,
    #[serde(rename = "doubleSided")]
    pub double_sided: bool,
}

#[derive(Serialize)]
pub struct Pbr {
    #[serde(rename = "baseColorFactor")]
    pub base_color_factor: [f64; 4],
    #[serde(rename = "metallicFactor")]
    pub metallic_factor: f64,
    #[serde(rename = "roughnessFactor")]
    pub roughness_factor: f64,
}

#[derive(Serialize)]
pub struct Mesh {
    pub name: &'static str,
    pub primitives: Vec<Primitive>,
    pub weights: Vec<f64>,
    pub extras: MeshExtras,
}

#[derive(Serialize)]
pub struct MeshExtras {
    #[serde(rename = "targetNames")]
    pub target_names: Vec<String>,
}

#[derive(Serialize)]
pub struct Primitive {
    pub attributes: Attributes,
    pub indices: usize,
    pub material: usize,
    pub targets: Vec<MorphTarget>,
}

#[derive(Serialize)]
pub struct Attributes {
    #[serde(rename = "POSITION")]
    pub position: usize,
    #[serde(rename = "NORMAL")]
    pub normal: usize,
    #[serde(rename = "COLOR_0")]
    pub color: usize,
    #[serde(rename = "JOINTS_0")]
    pub joints: usize,
    #[serde(rename = "WEIGHTS_0")]
    pub weights: usize,
}

/// A morph target's accessors: its position and normal deltas, and the
/// colour deltas of the wrinkles where the target has any.
#[derive(Serialize)]
pub struct MorphTarget {
    #[serde(rename = "POSITION")]
    pub position: usize,
    #[serde(rename = "NORMAL")]
    pub normal: usize,
    #[serde(rename = "COLOR_0", skip_serializing_if = "Option::is_none")]
    pub color: Option<usize>,
}

#[derive(Serialize)]
pub struct DocumentExtras {
    pub units: &'static str,
    pub axes: &'static str,
    pub jaw: String,
}

#[derive(Serialize)]
pub struct Animation {
    pub name: String,
    pub samplers: Vec<Sampler>,
    pub channels: Vec<Channel>,
}

#[derive(Serialize)]
pub struct Sampler {
    pub input: usize,
    pub output: usize,
    pub interpolation: &'static str,
}

#[derive(Serialize)]
pub struct Channel {
    pub sampler: usize,
    pub target: ChannelTarget,
}

#[derive(Serialize)]
pub struct ChannelTarget {
    pub node: usize,
    pub path: &'static str,
}

#[derive(Serialize)]
pub struct Buffer {
    #[serde(rename = "byteLength")]
    pub byte_length: usize,
}

#[derive(Serialize)]
pub struct BufferView {
    pub buffer: usize,
    #[serde(rename = "byteOffset")]
    pub byte_offset: usize,
    #[serde(rename = "byteLength")]
    pub byte_length: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<u32>,
}

/// An accessor: dense (with a buffer view) or sparse (zeros but at the
/// sparse indices).
#[derive(Serialize)]
pub struct Accessor {
    #[serde(rename = "bufferView", skip_serializing_if = "Option::is_none")]
    pub buffer_view: Option<usize>,
    #[serde(rename = "componentType")]
    pub component_type: u32,
    pub count: usize,
    #[serde(rename = "type")]
    pub kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sparse: Option<Sparse>,
}

#[derive(Serialize)]
pub struct Sparse {
    pub count: usize,
    pub indices: SparseIndices,
    pub values: SparseValues,
}

#[derive(Serialize)]
pub struct SparseIndices {
    #[serde(rename = "bufferView")]
    pub buffer_view: usize,
    #[serde(rename = "componentType")]
    pub component_type: u32,
}

#[derive(Serialize)]
pub struct SparseValues {
    #[serde(rename = "bufferView")]
    pub buffer_view: usize,
}

/// An accessor that an avatar export adds to someone else's glb: float
/// components, bounds (when given) written as Rust prints an `f32`.
#[derive(Serialize)]
pub struct AddedAccessor {
    #[serde(rename = "bufferView")]
    pub buffer_view: usize,
    #[serde(rename = "componentType")]
    pub component_type: u32,
    pub count: usize,
    #[serde(rename = "type")]
    pub kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<[Box<serde_json::value::RawValue>; 1]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<[Box<serde_json::value::RawValue>; 1]>,
}

/// `x` as Rust's `Display` prints it (`0`, `0.04`), as a JSON number.
pub fn f32_number(x: f32) -> Box<serde_json::value::RawValue> {
    let text = if x.is_finite() {
        x.to_string()
    } else {
        "null".into()
    };
    serde_json::value::RawValue::from_string(text).expect("a decimal is a JSON number")
}

/// `f32`s as the `f64`s they are.
pub fn wide<const N: usize>(v: [f32; N]) -> [f64; N] {
    v.map(f64::from)
}
