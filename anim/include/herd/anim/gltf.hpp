#pragma once
// glTF 2.0 import and export of skinned, textured, animated models (through tinygltf).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// Loads a skinned glTF 2.0 model (.gltf with external or data-URI buffers and images, or .glb).
/// Joints come out parents first; non-joint nodes above the skeleton are folded into the roots.
/// Problems that still leave a usable model (a texture that cannot be loaded, ignored morph
/// targets, channels on non-joint nodes, ...) are appended to `warnings` when it is given, one
/// line each; everything else is an Error "FILE: ELEMENT: reason".
/// Files that ask too much (anim/limits.hpp) are an Error before the allocation; external URIs
/// resolve only inside the file's folder (an absolute path or a ".." is an Error naming the URI).
Result<Model> load_gltf(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

/// Loads a model from bytes in memory (a GLB, or a .gltf's JSON), named `name` in messages.
/// Buffers and images must be inside (GLB chunks, data URIs): external URIs are an Error.
Result<Model> load_gltf(std::span<const std::uint8_t> bytes, const std::string& name,
                        std::vector<std::string>* warnings = nullptr);

/// Writes a model as a self-contained GLB: one buffer, images as PNG in buffer views, masks as
/// extra images listed in the root's extras ("herd_masks"), clip durations in animation extras.
/// The model is checked first; nothing is written when it is inconsistent or the write fails.
/// `encoded_images[i]`, where given and not empty, is model.images[i] already encoded as PNG
/// (encode_png(), say for a file written beside the model): it is embedded as it is instead of
/// encoded again. One whose header gives another size than the image's is an Error.
Status save_glb(const Model& model, const std::filesystem::path& path,
                std::span<const std::vector<std::uint8_t>> encoded_images = {});

}  // namespace herd::anim
