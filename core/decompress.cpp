#include "core/decompress.hpp"

#include <algorithm>
#include <climits>

#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include "core/error.hpp"

namespace magnav {

namespace {

// One codec's streaming decoder: step() moves what it can from the input to the output and
// says whether the stream ended, or failed.
class Decoder {
 public:
  explicit Decoder(std::string_view codec) {
    if (codec == "zstd") z_ = ZSTD_createDCtx();
    if (codec == "lz4" && LZ4F_isError(LZ4F_createDecompressionContext(&l_, LZ4F_VERSION))) l_ = nullptr;
    if (codec == "bz2") {
      b_ = new bz_stream{};
      if (BZ2_bzDecompressInit(b_, 0, 0) != BZ_OK) {
        delete b_;
        b_ = nullptr;
      }
    }
  }
  ~Decoder() {
    if (z_) ZSTD_freeDCtx(z_);
    if (l_) LZ4F_freeDecompressionContext(l_);
    if (b_) BZ2_bzDecompressEnd(b_), delete b_;
  }
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;
  bool ready() const { return z_ || l_ || b_; }

  enum class Step { more, ended, failed };
  // Input [read, in.size()) into output [written, out_n), the counters moved on.
  Step step(std::string_view in, std::size_t& read, char* out, std::size_t out_n, std::size_t& written) {
    if (z_) {
      ZSTD_inBuffer src{in.data(), in.size(), read};
      ZSTD_outBuffer dst{out, out_n, written};
      const std::size_t r = ZSTD_decompressStream(z_, &dst, &src);
      read = src.pos, written = dst.pos;
      return ZSTD_isError(r) ? Step::failed : r == 0 ? Step::ended : Step::more;
    }
    if (l_) {
      std::size_t produced = out_n - written, consumed = in.size() - read;
      const std::size_t r = LZ4F_decompress(l_, out + written, &produced, in.data() + read, &consumed, nullptr);
      read += consumed, written += produced;
      return LZ4F_isError(r) ? Step::failed : r == 0 ? Step::ended : Step::more;
    }
    // bz2 counts in unsigned ints: at most UINT_MAX bytes a step either way.
    b_->next_in = const_cast<char*>(in.data() + read);
    b_->avail_in = static_cast<unsigned>(std::min<std::size_t>(in.size() - read, UINT_MAX));
    b_->next_out = out + written;
    b_->avail_out = static_cast<unsigned>(std::min<std::size_t>(out_n - written, UINT_MAX));
    const unsigned in_before = b_->avail_in, out_before = b_->avail_out;
    const int r = BZ2_bzDecompress(b_);
    read += in_before - b_->avail_in, written += out_before - b_->avail_out;
    return r == BZ_STREAM_END ? Step::ended : r == BZ_OK ? Step::more : Step::failed;
  }

 private:
  ZSTD_DCtx* z_ = nullptr;
  LZ4F_dctx* l_ = nullptr;
  bz_stream* b_ = nullptr;
};

}  // namespace

std::string decompressed(std::string_view codec, std::string_view in, uint64_t size, const std::string& where) {
  std::string out;
  decompress_into(out, codec, in, size, where);
  return out;
}

void decompress_into(std::string& out, std::string_view codec, std::string_view in, uint64_t size,
                     const std::string& where) {
  const auto damaged = [&] {
    return InputError(where + "a " + std::string(codec) + " chunk that does not decompress (a damaged file)");
  };
  out.clear();
  if (size == 0) return;
  Decoder decoder(codec);
  if (!decoder.ready()) throw damaged();
  // As much as the buffer already holds, else what the input is likely to hold: a chunk
  // that claims more than it holds is not given that memory up front.
  out.resize(
      static_cast<std::size_t>(std::min<uint64_t>(size, std::max<uint64_t>(out.capacity(), 4 * in.size() + 4096))));
  std::size_t written = 0, read = 0;
  Decoder::Step step = Decoder::Step::more;
  while (step == Decoder::Step::more) {
    if (written == out.size()) {
      if (out.size() >= size) break;  // full, the stream not ended: more than it claims
      out.resize(static_cast<std::size_t>(std::min<uint64_t>(size, 2 * out.size())));
    }
    const std::size_t before_read = read, before_written = written;
    step = decoder.step(in, read, out.data(), out.size(), written);
    if (step == Decoder::Step::more && read == before_read && written == before_written && written < out.size()) {
      step = Decoder::Step::failed;  // no progress with room to write: the input ran out
    }
  }
  if (step != Decoder::Step::ended || written != size) throw damaged();
  out.resize(written);
}

}  // namespace magnav
