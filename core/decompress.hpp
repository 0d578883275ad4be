// The compressed blocks bags hold, decompressed: zstd and lz4 (frame format) in MCAP chunks,
// bz2 and lz4 in ROS 1 bag chunks.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace magnav {

// The stream `in` of `codec` ("zstd", "lz4" or "bz2") decompressed into what it holds,
// which must be `size` bytes. The output grows as the stream yields it, so a block that
// claims more than it holds costs no more memory than it holds. Throws InputError
// beginning with `where` for a stream that does not decompress to `size` bytes.
std::string decompressed(std::string_view codec, std::string_view in, uint64_t size, const std::string& where);
// The same into `out`, whose memory is reused (a reader of many chunks touches fresh pages
// once, not at every chunk).
void decompress_into(std::string& out, std::string_view codec, std::string_view in, uint64_t size,
                     const std::string& where);

}  // namespace magnav
