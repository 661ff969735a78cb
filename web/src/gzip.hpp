#pragma once
// gzip compression of response bodies (response.cpp); no httplib here, so bench/ can time it.
#include <string>
#include <string_view>

namespace eyesim::web {

/// `data` compressed as one gzip member (RFC 1952) at zlib level `level` in [1, 9]. Throws
/// std::runtime_error if zlib fails (it does not on valid input and memory).
std::string gzip(std::string_view data, int level);

}  // namespace eyesim::web
