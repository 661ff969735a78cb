#pragma once
/// The XML toolkit of the .osim reader (private to engine/src/interop/; pugixml stays behind it).
/// Every reader is strict: a value that is not what OpenSim would accept throws InputError whose
/// where() is the element's path in the document (path_of), so a user can find the bad line.
#include <pugixml.hpp>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eyesim/engine/eye_model.hpp"

namespace eyesim::osim {

using Node = pugi::xml_node;

/// The element's path for messages, e.g.
/// "OpenSimDocument/Model/ForceSet/objects/Thelen2003Muscle[name=r_LR]".
std::string path_of(Node n);

/// Throws InputError(path_of(n), reason).
[[noreturn]] void fail(Node n, const std::string& reason);

/// The element's text without leading and trailing white space ("" for a null node).
std::string text_of(Node n);

/// The element's white-space separated numbers; a token that is not a finite number fails at `n`.
std::vector<double> numbers_of(Node n);
/// Exactly one number; fails at `n` otherwise.
double number_of(Node n);
/// Exactly three numbers (a point or direction, the file's units and axes); fails otherwise.
Vec3 vec3_of(Node n);
/// "true" or "false"; fails otherwise.
bool bool_of(Node n);

/// A property that OpenSim fills with `fallback` when the child element `tag` is absent; an empty
/// element is an error for these (only the curves' optional properties may be empty).
double number_or(Node parent, const char* tag, double fallback);
/// As number_or, for a boolean property.
bool bool_or(Node parent, const char* tag, bool fallback);
/// An optional property: nullopt when absent or empty (OpenSim's "unset").
std::optional<double> optional_number(Node parent, const char* tag);

/// Every child element of `n` must be in `known` (physical, read by the caller) or visual
/// (meshes, colours: ignored); anything else fails at that child, so nothing is dropped without
/// a word.
void allow_only(Node n, std::initializer_list<std::string_view> known);

/// The last component of a socket path ("../../../ground" -> "ground").
std::string last_component(const std::string& path);

}  // namespace eyesim::osim
