#pragma once
/// Errors that travel with the call (STYLE.md §5): bad user input throws InputError naming where
/// the input was wrong; a solver that does not converge returns a status instead.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace eyesim {

/// Bad input from a file, the command line or an HTTP body. `where()` is the JSON path
/// ("muscles.SO.optimal_fiber_length_mm") or the argument name ("--activation"); `what()` is
/// the full message "<where>: <reason>". The CLI maps it to exit code 2, the server to HTTP 4xx.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& reason)
      : std::runtime_error(where.empty() ? reason : where + ": " + reason),
        where_(std::move(where)),
        reason_(reason) {}
  const std::string& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string where_;
  std::string reason_;
};

/// A file could not be written (unwritable directory, full disk). Not bad input: the request was
/// valid and the machine refused it, so the CLI exits 1 and a server answers 500. The message
/// starts with the path.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A non-finite number about to leave the engine. Thrown by require_finite(); it means a bug or an
/// unguarded solver failure, and must never be turned into a chart or report.
class NonFiniteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws NonFiniteError naming `quantity` if `x` is NaN or infinite; returns x otherwise.
double require_finite(double x, const char* quantity);

/// Throws InputError(where, "must be in [lo, hi], got x") — numbers in %g, so 1e-9 prints as
/// 1e-09, not 0.000000 — unless lo <= x <= hi (NaN is out of range); returns x otherwise.
inline double require_in_range(double x, double lo, double hi, const std::string& where) {
  if (x >= lo && x <= hi) return x;
  const auto g = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  throw InputError(where, "must be in [" + g(lo) + ", " + g(hi) + "], got " + g(x));
}

}  // namespace eyesim
