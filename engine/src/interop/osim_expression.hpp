#pragma once
/// The expression parser of the .osim reader (private to engine/src/interop/): the polynomial
/// subset of OpenSim's Lepton expressions that eye models use in ExpressionBasedCoordinateForce
/// (docs/interop.md §Orbital tissue).
#include <map>
#include <string>
#include <utility>

#include "osim_xml.hpp"

namespace eyesim::osim {

/// Polynomial in q and qdot: (power of q, power of qdot) -> coefficient.
using Poly = std::map<std::pair<int, int>, double>;

/// Parses `text`, built of numbers, q, qdot, + - * ^ (non-negative integer exponents) and
/// parentheses, into its expanded polynomial. Anything else (division, functions, other names)
/// throws InputError at `where` (the <expression> element) naming the position.
Poly parse_polynomial(std::string text, Node where);

}  // namespace eyesim::osim
