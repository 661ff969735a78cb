// The expression parser of the .osim reader (osim_expression.hpp).
#include "osim_expression.hpp"

#include <cctype>
#include <cstdlib>
#include <string>

namespace eyesim::osim {
namespace {

Poly poly_mul(const Poly& a, const Poly& b) {
  Poly r;
  for (const auto& [ka, ca] : a)
    for (const auto& [kb, cb] : b) r[{ka.first + kb.first, ka.second + kb.second}] += ca * cb;
  return r;
}
Poly poly_add(Poly a, const Poly& b, double sign) {
  for (const auto& [k, c] : b) a[k] += sign * c;
  return a;
}

// Recursive descent over + - * ^ ( ) numbers, q and qdot (the subset eye models use; OpenSim's
// Lepton parser accepts more, and anything more is refused with the position).
class PolyParser {
 public:
  PolyParser(std::string text, Node where) : s_(std::move(text)), where_(where) {}
  Poly parse() {
    Poly p = expr();
    skip();
    if (i_ != s_.size()) error("unexpected \"" + s_.substr(i_) + "\"");
    return p;
  }

 private:
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  [[noreturn]] void error(const std::string& what) {
    fail(where_, "expression \"" + s_ + "\": " + what +
                     " (eyesim reads polynomials in q and qdot: numbers, q, qdot, + - * ^ and parentheses)");
  }
  Poly expr() {
    Poly p = term();
    for (;;) {
      if (eat('+')) p = poly_add(p, term(), 1);
      else if (eat('-')) p = poly_add(p, term(), -1);
      else return p;
    }
  }
  Poly term() {
    Poly p = power();
    while (eat('*')) p = poly_mul(p, power());
    skip();
    if (i_ < s_.size() && s_[i_] == '/') error("division is not supported");
    return p;
  }
  Poly power() {
    Poly base = unary();
    if (!eat('^')) return base;
    skip();
    size_t j = i_;
    while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j;
    if (j == i_) error("exponent must be a non-negative integer");
    const int n = std::stoi(s_.substr(i_, j - i_));
    i_ = j;
    Poly r{{{0, 0}, 1.0}};
    for (int k = 0; k < n; ++k) r = poly_mul(r, base);
    return r;
  }
  Poly unary() {
    if (eat('-')) return poly_mul(Poly{{{0, 0}, -1.0}}, unary());
    if (eat('+')) return unary();
    return primary();
  }
  Poly primary() {
    skip();
    if (eat('(')) {
      Poly p = expr();
      if (!eat(')')) error("missing \")\"");
      return p;
    }
    if (s_.compare(i_, 4, "qdot") == 0) {
      i_ += 4;
      return {{{0, 1}, 1.0}};
    }
    if (i_ < s_.size() && s_[i_] == 'q' && (i_ + 1 == s_.size() || !std::isalnum(static_cast<unsigned char>(s_[i_ + 1])))) {
      ++i_;
      return {{{1, 0}, 1.0}};
    }
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    const double x = std::strtod(begin, &end);
    if (end == begin) error("unexpected \"" + s_.substr(i_) + "\"");
    i_ += static_cast<size_t>(end - begin);
    return {{{0, 0}, x}};
  }
  std::string s_;
  Node where_;
  size_t i_ = 0;
};

}  // namespace

Poly parse_polynomial(std::string text, Node where) { return PolyParser(std::move(text), where).parse(); }

}  // namespace eyesim::osim
