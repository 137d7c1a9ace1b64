// The model file: a versioned JSON file that every command accepts in place
// of a task, with identical results (docs/formats.md).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "precon/formats/event_log.hpp"
#include "precon/learn/fwd.hpp"

namespace precon {

// 2: "learned" without the graphs' branches (version 1 files still load);
// 3: constraint statistics; 4: told facts ("told"); 5: parameters, objects
// and states ("parameters", docs/parameters.md); 6: the checksum XXH64
// ("xxh64:"), where 1 to 5 have FNV-1a ("fnv1a64:"), and told objects of
// parameters ("told": "fits", "does_not_fit"), which only version 6 reads.
// Every model is written as version 6; files of every earlier version
// still load, each checked with its own checksum.
inline constexpr int kModelFormatVersion = 6;
// The first version whose checksum is XXH64.
inline constexpr int kModelFormatVersionXxh64 = 6;
// The version written before version 6 for a model with told facts and no
// parameters.
inline constexpr int kModelFormatVersionWithTold = 4;
// The version written before version 6 for a model without told facts or
// parameters.
inline constexpr int kModelFormatVersionWithoutTold = 3;

[[nodiscard]] std::string save_model(const Model& model);
// The binary model file of `model` (docs/formats.md, "Binary model file"):
// the same model, loaded without reading text or building its index.
[[nodiscard]] std::string save_model_binary_file(const Model& model);
// What a model file named `path` holds: the binary form for a name ending
// in ".bin", the JSON (save_model) for any other.
[[nodiscard]] std::string save_model_as(const Model& model, std::string_view path);
// Throws InputError for a malformed, newer or inconsistent model file.
// Reads either form: the JSON, or the binary model file (docs/formats.md,
// "Binary model file"), known by its first bytes.
[[nodiscard]] Model load_model(std::string_view text, const std::string& file);

}  // namespace precon
