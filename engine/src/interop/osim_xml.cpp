// The XML toolkit of the .osim reader (osim_xml.hpp).
#include "osim_xml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "eyesim/engine/errors.hpp"

namespace eyesim::osim {
namespace {

std::string trimmed(const char* s) {
  std::string t(s);
  const auto b = t.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return t.substr(b, t.find_last_not_of(" \t\r\n") - b + 1);
}

bool is_visual(std::string_view tag) {
  static const std::set<std::string_view> kVisual = {"FrameGeometry", "attached_geometry", "Appearance",
                                                     "VisibleObject", "Mesh", "geometry", "default_color",
                                                     "display_preference", "SurfaceProperties"};
  return kVisual.count(tag) > 0;
}

}  // namespace

// "OpenSimDocument/Model/ForceSet/objects/Thelen2003Muscle[name=r_LR]".
std::string path_of(Node n) {
  std::vector<std::string> parts;
  for (; n && n.type() == pugi::node_element; n = n.parent()) {
    std::string p = n.name();
    if (const auto a = n.attribute("name"); a && p != "Model") p += std::string("[name=") + a.value() + "]";
    parts.push_back(std::move(p));
  }
  std::string out;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) out += (out.empty() ? "" : "/") + *it;
  return out;
}

[[noreturn]] void fail(Node n, const std::string& reason) { throw InputError(path_of(n), reason); }


std::string text_of(Node n) { return trimmed(n.child_value()); }

std::vector<double> numbers_of(Node n) {
  std::vector<double> out;
  std::istringstream in(text_of(n));
  std::string tok;
  while (in >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || !std::isfinite(x)) fail(n, "\"" + tok + "\" is not a finite number");
    out.push_back(x);
  }
  return out;
}

double number_of(Node n) {
  const auto v = numbers_of(n);
  if (v.size() != 1) fail(n, "expected one number, got \"" + text_of(n) + "\"");
  return v[0];
}

Vec3 vec3_of(Node n) {
  const auto v = numbers_of(n);
  if (v.size() != 3) fail(n, "expected three numbers, got \"" + text_of(n) + "\"");
  return {v[0], v[1], v[2]};
}

bool bool_of(Node n) {
  const std::string t = text_of(n);
  if (t == "true") return true;
  if (t == "false") return false;
  fail(n, "expected true or false, got \"" + t + "\"");
}

// A property that OpenSim fills with `fallback` when the element is absent; an empty element is
// an error for these (only the curves' optional properties may be empty, see optional_number).
double number_or(Node parent, const char* tag, double fallback) {
  const Node n = parent.child(tag);
  if (!n) return fallback;
  if (text_of(n).empty()) fail(n, "empty value (OpenSim requires one here)");
  return number_of(n);
}
bool bool_or(Node parent, const char* tag, bool fallback) {
  const Node n = parent.child(tag);
  return n ? bool_of(n) : fallback;
}
// An optional property: nullopt when absent or empty (OpenSim's "unset").
std::optional<double> optional_number(Node parent, const char* tag) {
  const Node n = parent.child(tag);
  if (!n || text_of(n).empty()) return std::nullopt;
  return number_of(n);
}


// Every child element must be known (physical, read below) or visual (ignored): nothing is dropped
// without a word.
void allow_only(Node n, std::initializer_list<std::string_view> known) {
  for (Node c : n.children()) {
    if (c.type() != pugi::node_element || is_visual(c.name())) continue;
    if (std::find(known.begin(), known.end(), std::string_view(c.name())) == known.end())
      fail(c, "unsupported element (eyesim cannot represent it; docs/interop.md lists what is read)");
  }
}

// The last component of a socket path ("../../../ground" -> "ground").
std::string last_component(const std::string& path) {
  const auto s = path.find_last_of('/');
  return s == std::string::npos ? path : path.substr(s + 1);
}

}  // namespace eyesim::osim
