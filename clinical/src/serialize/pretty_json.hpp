#pragma once
// Inside eyesim_clinical only: a streaming writer of the exact bytes nlohmann::json::dump(2) prints
// for a document written through it, without building the document as a json value (a Hess answer's
// tree of std::maps cost most of its 0.4–0.6 ms, docs/benchmarks.md session 8). The caller writes
// each object's keys in nlohmann's order (std::map: byte-wise ascending). Numbers are written with
// nlohmann's own shortest round-trip formatter, strings with its escaping. Tested for byte equality
// against dump(2) (tests/unit/clinical/hess_json_writer_test.cpp).
#include <nlohmann/json.hpp>
#include <array>
#include <cmath>
#include <string>
#include <string_view>

namespace eyesim::clinical::detail {

class PrettyJson {
 public:
  /// Appends to `out`.
  explicit PrettyJson(std::string& out) : out_(out) {}

  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }

  /// The next member's key (inside an object; `k` is written as given: plain ASCII, no escapes).
  void key(std::string_view k) {
    separate();
    out_ += '"';
    out_ += k;
    out_ += "\": ";
    after_key_ = true;
  }

  /// A number: nlohmann's formatter (e.g. "15.0", "-0.0", "1e-05"). A NaN or infinity is written as
  /// dump() writes it ("null") and clears finite(): the caller must not let such a document out.
  void number(double x) {
    element();
    if (!std::isfinite(x)) {
      finite_ = false;
      out_ += "null";
      return;
    }
    std::array<char, 64> buf;
    char* end = nlohmann::detail::to_chars(buf.data(), buf.data() + buf.size(), x);
    out_.append(buf.data(), static_cast<size_t>(end - buf.data()));
  }
  void boolean(bool b) {
    element();
    out_ += b ? "true" : "false";
  }
  void null() {
    element();
    out_ += "null";
  }
  /// A string, escaped as dump() escapes it (throws nlohmann's type_error 316 on invalid UTF-8, as dump()).
  void string(std::string_view s) {
    element();
    bool plain = true;
    for (const char ch : s) {
      const auto u = static_cast<unsigned char>(ch);
      if (u < 0x20 || u > 0x7e || ch == '"' || ch == '\\') {
        plain = false;
        break;
      }
    }
    if (plain) {
      out_ += '"';
      out_ += s;
      out_ += '"';
    } else {
      out_ += nlohmann::json(std::string(s)).dump();
    }
  }

  /// Whether every number written was finite.
  bool finite() const { return finite_; }

 private:
  struct Level {
    int count = 0;  // members or elements written so far
  };

  // Before a member's key, or before an array element: the comma, the newline and the indent.
  void separate() {
    Level& l = stack_[depth_ - 1];
    out_ += l.count++ == 0 ? "\n" : ",\n";
    out_.append(2 * static_cast<size_t>(depth_), ' ');
  }
  // Before any value: array elements are separated here, members by key().
  void element() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (depth_ > 0) separate();
  }
  void open(char bracket) {
    element();
    out_ += bracket;
    stack_[depth_++] = Level{0};
  }
  void close(char bracket) {
    const Level l = stack_[--depth_];
    if (l.count > 0) {
      out_ += '\n';
      out_.append(2 * static_cast<size_t>(depth_), ' ');
    }
    out_ += bracket;
  }

  std::string& out_;
  std::array<Level, 16> stack_{};  // nesting depth at most 16 (a Hess answer: 7)
  int depth_ = 0;
  bool after_key_ = false;
  bool finite_ = true;
};

}  // namespace eyesim::clinical::detail
