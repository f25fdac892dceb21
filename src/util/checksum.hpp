#pragma once
#include <cstddef>
#include <cstdint>

namespace hibmpm {

/// FNV-1a 64-bit hash, continued from `seed`; guards checkpoints against corruption.
std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t seed = 0xcbf29ce484222325ULL);

}  // namespace hibmpm
