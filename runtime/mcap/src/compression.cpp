#include "coflow/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <string>

namespace coflow::mcap {

namespace {

std::vector<std::uint8_t> lz4_compress(const std::vector<std::uint8_t>& in) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = in.size();  // lets a reader size its buffer up front
  std::vector<std::uint8_t> out(LZ4F_compressFrameBound(in.size(), &prefs));
  const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
  if (LZ4F_isError(n) != 0U) throw McapError(std::string("lz4: ") + LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<std::uint8_t> zstd_compress(const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(in.size()));
  // Level 3 (zstd's default): most of the ratio of higher levels at a fraction of the CPU.
  const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
  if (ZSTD_isError(n) != 0U) throw McapError(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<std::uint8_t> lz4_decompress(const std::uint8_t* data, std::size_t size,
                                         std::vector<std::uint8_t> out) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)) != 0U)
    throw McapError("lz4: no decompression context");
  std::size_t in_pos = 0;
  std::size_t out_pos = 0;
  std::size_t hint = 1;
  while (hint != 0 && in_pos < size) {
    std::size_t out_n = out.size() - out_pos;
    std::size_t in_n = size - in_pos;
    hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_n, data + in_pos, &in_n, nullptr);
    if (LZ4F_isError(hint) != 0U) {
      LZ4F_freeDecompressionContext(ctx);
      throw McapError(std::string("lz4 chunk: ") + LZ4F_getErrorName(hint));
    }
    in_pos += in_n;
    out_pos += out_n;
    if (in_n == 0 && out_n == 0) break;  // no progress: output full or input cut short
  }
  LZ4F_freeDecompressionContext(ctx);
  if (hint != 0 || out_pos != out.size())
    throw McapError("lz4 chunk: decompressed " + std::to_string(out_pos) + " of " +
                    std::to_string(out.size()) + " bytes (truncated or corrupt)");
  return out;
}

}  // namespace

std::vector<std::uint8_t> compress(Compression c, const std::vector<std::uint8_t>& in) {
  switch (c) {
    case Compression::kLz4:
      return lz4_compress(in);
    case Compression::kZstd:
      return zstd_compress(in);
    case Compression::kNone:
      break;
  }
  return in;
}

std::vector<std::uint8_t> decompress(std::string_view compression, const std::uint8_t* data,
                                     std::size_t size, std::uint64_t uncompressed_size) {
  // A chunk larger than this is not one coflow's reader takes on trust from a length field.
  constexpr std::uint64_t kMaxChunkBytes = 1ULL << 32U;
  if (uncompressed_size > kMaxChunkBytes)
    throw McapError("chunk claims " + std::to_string(uncompressed_size) + " bytes uncompressed");
  std::vector<std::uint8_t> out(static_cast<std::size_t>(uncompressed_size));
  if (compression.empty()) {
    if (size != uncompressed_size)
      throw McapError("uncompressed chunk of " + std::to_string(size) + " bytes, " +
                      std::to_string(uncompressed_size) + " announced");
    out.assign(data, data + size);
    return out;
  }
  if (compression == "lz4") return lz4_decompress(data, size, std::move(out));
  if (compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
    if (ZSTD_isError(n) != 0U) throw McapError(std::string("zstd chunk: ") + ZSTD_getErrorName(n));
    if (n != out.size())
      throw McapError("zstd chunk: " + std::to_string(n) + " bytes, " + std::to_string(out.size()) +
                      " announced");
    return out;
  }
  throw McapError("chunk compression '" + std::string(compression) + "' is not supported");
}

}  // namespace coflow::mcap
