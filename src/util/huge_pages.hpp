// Large buffers written once from start to end (an event log's steps, a
// file's text) are faulted in a 4 KB page at a time; under virtualization
// that is a large part of learning a big log. Where the kernel offers
// transparent huge pages on request, asking for them cuts the faults 512-fold.
#pragma once

#include <cstddef>

namespace precon::detail {

// A hint for the buffer [data, data + bytes) not yet written: back it with
// huge pages where possible. Does nothing for small buffers or elsewhere.
void advise_huge_pages(const void* data, std::size_t bytes);

// Room for `size` elements in `buffer` (a std::vector or std::string not yet
// written), on huge pages where possible.
template <typename Buffer>
void reserve_on_huge_pages(Buffer& buffer, std::size_t size) {
  buffer.reserve(size);
  advise_huge_pages(buffer.data(), buffer.capacity() * sizeof(*buffer.data()));
}

}  // namespace precon::detail
