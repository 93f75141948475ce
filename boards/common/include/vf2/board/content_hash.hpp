#pragma once
// Content hashes and byte helpers shared by the map file and the flash store.
// The hash is BLAKE2b with a 32-byte digest (libsodium crypto_generichash): fast, keyless, and a
// cryptographic hash, so a map's hash named in a signed configuration pins the exact map bytes.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vf2::board {

inline constexpr std::size_t kHashBytes = 32;
using ContentHash = std::array<std::uint8_t, kHashBytes>;

// BLAKE2b-256 of the concatenation of `parts` (hashing in pieces gives the same digest as one buffer).
[[nodiscard]] ContentHash blake2b_256(std::string_view data);
[[nodiscard]] ContentHash blake2b_256(std::string_view first, std::string_view second);

// Lower-case hex, two digits per byte.
[[nodiscard]] std::string to_hex(const std::uint8_t* bytes, std::size_t count);
[[nodiscard]] std::string to_hex(const ContentHash& h);
// Exactly 2·N lower- or upper-case hex digits → bytes; nullopt otherwise.
[[nodiscard]] std::optional<std::string> from_hex(std::string_view hex);
[[nodiscard]] std::optional<ContentHash> hash_from_hex(std::string_view hex);

// Initialises libsodium once (thread-safe, idempotent); throws std::runtime_error if it cannot.
void ensure_sodium();

}  // namespace vf2::board
