// A text gzipped in memory (one gzip member, zlib's level 6): the gzipped
// XES input of the tests and of bench/log_import_bench.cpp.
#pragma once

#include <zlib.h>

#include <string>

namespace precon::test {

inline std::string gzipped(const std::string& text) {
  // Room for what deflate writes at worst, and the gzip header and trailer.
  std::string out(compressBound(static_cast<uLong>(text.size())) + 32, '\0');
  z_stream s{};
  deflateInit2(&s, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  // zlib's input pointer is not const; deflate only reads through it.
  s.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  s.avail_in = static_cast<uInt>(text.size());
  s.next_out = reinterpret_cast<Bytef*>(out.data());
  s.avail_out = static_cast<uInt>(out.size());
  deflate(&s, Z_FINISH);
  out.resize(s.total_out);
  deflateEnd(&s);
  return out;
}

}  // namespace precon::test
