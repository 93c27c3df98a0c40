#pragma once
// glTF 2.0 loading (tinygltf): .gltf with its external .bin and images, or .glb. The
// result is flat, GPU-ready data: one draw item per mesh primitive instance with its
// world transform (node hierarchy applied), float attributes, uint32 indices, metal-
// rough materials, and the images' encoded bytes (the browser decodes them; nothing
// is decoded here). Hostile input gives a specific error, never a crash.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lumicap {

// A texture slot of a material: the image, its sampler and how its UVs are found.
struct GltfTextureRef {
  int image = -1;    // index into GltfScene::images, -1 for none
  int texCoord = 0;  // TEXCOORD_0 or TEXCOORD_1 (KHR_texture_transform's texCoord applied)
  // Sampler (glTF / GL enums). Filters -1: the file names none (the renderer's default,
  // trilinear). Wraps default to REPEAT as the spec says.
  int wrapS = 10497;
  int wrapT = 10497;
  int minFilter = -1;
  int magFilter = -1;
  // KHR_texture_transform: uv' = uvFromTexcoord * (uv, 1), a 3x3 affine map, column-major
  // (identity when the slot has no transform).
  std::array<float, 9> uvFromTexcoord{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

enum class AlphaMode : int { Opaque = 0, Mask = 1, Blend = 2 };

struct GltfMaterial {
  std::string name;
  std::array<float, 4> baseColorFactor{1, 1, 1, 1};
  GltfTextureRef baseColorTexture;
  float metallicFactor = 1;
  float roughnessFactor = 1;
  GltfTextureRef metallicRoughnessTexture;
  GltfTextureRef normalTexture;
  float normalScale = 1;
  GltfTextureRef occlusionTexture;
  float occlusionStrength = 1;
  GltfTextureRef emissiveTexture;
  std::array<float, 3> emissiveFactor{0, 0, 0};
  float emissiveStrength = 1;  // KHR_materials_emissive_strength
  float ior = 1.5f;            // KHR_materials_ior: dielectric F0 = ((ior - 1) / (ior + 1))^2
  // KHR_materials_specular: a dielectric's F0 = min(F0(ior) colour, 1) strength, F90 =
  // strength; strength = specularFactor x texture A, colour = specularColorFactor x RGB.
  float specularStrength = 1;
  GltfTextureRef specularStrengthTexture;
  std::array<float, 3> specularColorFactor{1, 1, 1};
  GltfTextureRef specularColorTexture;
  // KHR_materials_pbrSpecularGlossiness (archived, still in files): baseColorFactor and
  // baseColorTexture then hold its diffuse, metallicRoughnessTexture its
  // specular-glossiness texture (RGB specular, sRGB; A glossiness, linear).
  bool specularGlossiness = false;
  std::array<float, 3> specularFactor{1, 1, 1};
  float glossinessFactor = 1;
  // KHR_materials_clearcoat: a dielectric coat (F0 0.04) over the material; strength =
  // clearcoatFactor x texture R, roughness = clearcoatRoughnessFactor x texture G, its own
  // normal map (or the geometric normal).
  float clearcoatFactor = 0;
  GltfTextureRef clearcoatTexture;
  float clearcoatRoughnessFactor = 0;
  GltfTextureRef clearcoatRoughnessTexture;
  GltfTextureRef clearcoatNormalTexture;
  float clearcoatNormalScale = 1;
  // KHR_materials_sheen: colour = sheenColorFactor x texture RGB (sRGB), roughness =
  // sheenRoughnessFactor x texture A.
  std::array<float, 3> sheenColorFactor{0, 0, 0};
  GltfTextureRef sheenColorTexture;
  float sheenRoughnessFactor = 0;
  GltfTextureRef sheenRoughnessTexture;
  // KHR_materials_transmission: the share of light passing through the surface =
  // transmissionFactor x texture R. KHR_materials_volume: thickness = thicknessFactor x
  // texture G (the mesh's units; 0: thin-walled), Beer-Lambert attenuation to
  // attenuationColor after attenuationDistance (world units; 0 here: infinite, the
  // extension's default).
  float transmissionFactor = 0;
  GltfTextureRef transmissionTexture;
  float thicknessFactor = 0;
  GltfTextureRef thicknessTexture;
  float attenuationDistance = 0;
  std::array<float, 3> attenuationColor{1, 1, 1};
  bool unlit = false;          // KHR_materials_unlit: base colour as shown, no lighting
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;
  bool doubleSided = false;
};

// ---- Animation (glTF 2.0, 3.7.2.2 morph targets, 3.7.3 skins, 3.11 animations) ----
// Loaded as data; web/src/render/gltfAnimation.ts poses the model per frame (off the
// capture's path). The primitives above stay the rest pose.
struct GltfNode {
  int parent = -1;
  // Rest transform: T R S (rotation as a quaternion x, y, z, w), or a matrix (a node with
  // a matrix is not animated: glTF 2.0, 3.5.3).
  std::array<float, 3> translation{0, 0, 0};
  std::array<float, 4> rotation{0, 0, 0, 1};
  std::array<float, 3> scale{1, 1, 1};
  bool hasMatrix = false;
  std::array<float, 16> matrix{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // column-major
  std::vector<float> weights;  // its mesh's morph weights at rest (node.weights, else mesh.weights)
};

struct GltfSkin {
  std::vector<int> joints;                 // node indices
  std::vector<float> inverseBindMatrices;  // 16 per joint, column-major (identity when absent)
};

enum class GltfAnimationPath : int { Translation = 0, Rotation = 1, Scale = 2, Weights = 3 };
enum class GltfInterpolation : int { Step = 0, Linear = 1, CubicSpline = 2 };

// One channel with its sampler's keyframes (times in seconds; values `components` per
// key, times 3 for CUBICSPLINE: in-tangent, value, out-tangent).
struct GltfAnimationChannel {
  int node = -1;
  GltfAnimationPath path = GltfAnimationPath::Translation;
  GltfInterpolation interpolation = GltfInterpolation::Linear;
  int components = 3;
  std::vector<float> times;
  std::vector<float> values;
};

struct GltfAnimation {
  std::string name;
  float durationSeconds = 0;  // the last keyframe time over all channels
  std::vector<GltfAnimationChannel> channels;
};

struct GltfPrimitive {
  std::vector<float> positions;  // xyz per vertex, model space
  std::vector<float> normals;    // xyz
  std::vector<float> tangents;   // xyzw (w: bitangent sign)
  std::vector<float> texcoords;  // uv (TEXCOORD_0), zeros when absent
  std::vector<float> texcoords1; // uv (TEXCOORD_1), empty when absent
  std::vector<float> colors;     // rgba (COLOR_0, linear; alpha 1 for a VEC3), empty when absent
  std::vector<std::uint32_t> indices;
  int material = -1;                       // -1: the default material
  std::array<float, 16> worldFromModel{};  // column-major
  bool normalsDerived = false;
  bool tangentsDerived = false;
  // For posing: the node that places this instance, its skin (-1: none), JOINTS_0 and
  // WEIGHTS_0 (4 per vertex, empty without a skin), and morph targets' deltas (one array
  // per target, 3 per vertex; normals empty when the target has none).
  int node = -1;
  int skin = -1;
  std::vector<float> joints;
  std::vector<float> weights;
  std::vector<std::vector<float>> targetPositions;
  std::vector<std::vector<float>> targetNormals;
};

struct GltfImage {
  std::string name;
  std::string mimeType;  // image/png or image/jpeg
  std::vector<std::uint8_t> bytes;
};

struct GltfScene {
  std::vector<GltfPrimitive> primitives;
  std::vector<GltfMaterial> materials;
  std::vector<GltfImage> images;
  std::array<float, 3> boundsMin{0, 0, 0};  // world space, over all primitives
  std::array<float, 3> boundsMax{0, 0, 0};
  std::vector<GltfNode> nodes;
  std::vector<GltfSkin> skins;
  std::vector<GltfAnimation> animations;
  std::vector<std::string> warnings;
  std::string error;  // empty on success
  std::size_t vertexCount() const;
  std::size_t indexCount() const;
};

// The glTF extensions the loader and renderer implement: a file that requires any other
// is refused, naming it; one that only uses another gets a warning (its fallback is drawn).
extern const char* const kSupportedGltfExtensions[];
extern const std::size_t kSupportedGltfExtensionCount;

// Files a .gltf refers to (buffers, images), by their URI as written in the JSON.
using GltfExternalFiles = std::map<std::string, std::vector<std::uint8_t>>;

// Error messages are capped: untrusted names and parser messages are clipped to fit.
constexpr std::size_t kMaxGltfErrorChars = 400;

// What a phone browser can hold: 2M vertices are 96 MB of attributes (position,
// normal, tangent, UV) and 6M indices 24 MB, on the GPU and again while loading in the
// wasm heap, which never shrinks. Every mesh instance is a GPU copy.
struct GltfLimits {
  std::size_t maxVertices = 2'000'000;
  std::size_t maxIndices = 6'000'000;
  std::size_t maxMeshInstances = 4096;
  std::size_t maxAnimationKeys = 4'000'000;  // keyframe floats over all channels
  std::size_t maxJoints = 1024;              // per skin
};

// Loads a .glb (binary) or .gltf (JSON, with its external files).
GltfScene loadGltf(const std::uint8_t* bytes, std::size_t size, bool binary, const GltfExternalFiles& external = {},
                   const GltfLimits& limits = {});

}  // namespace lumicap
