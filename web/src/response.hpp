#pragma once
// Response bodies and their encoding. Debian's cpp-httplib 0.11.4 (built with
// CPPHTTPLIB_BROTLI_SUPPORT) compresses every text, JSON or SVG body that res.set_content() holds
// with Brotli at quality 11 whenever the request's Accept-Encoding names "br" — every browser does.
// That is ~140 ms of CPU for one 36 kB Hess answer and ~270 ms for the 80 kB UI bundle
// (docs/benchmarks.md, session 7), far more than computing the answer. The library has no switch for
// it, but it never compresses a body given as a content provider of known length, so the server sets
// its bodies here: the API's answers unencoded (the loopback and a clinic's LAN carry 36 kB in well
// under a millisecond), the embedded UI files gzip-compressed once at level 9 (static_files.cpp).
#include "gzip.hpp"
#include "http.hpp"

#include <string>
#include <string_view>

namespace eyesim::web {

/// Sets `body` as the response with Content-Type `type`, sent exactly as given (no Content-Encoding
/// is added by httplib). An empty body is sent as an empty body. Never throws but std::bad_alloc.
void set_body(httplib::Response& res, std::string body, const std::string& type);

/// True if the request's Accept-Encoding accepts gzip: the token "gzip" (or "*") is listed and not
/// with q=0. Case-insensitive, as RFC 9110 §12.5.3 says.
bool accepts_gzip(const httplib::Request& req);

}  // namespace eyesim::web
