#pragma once

namespace eyesim {
/// The eyesim version ("major.minor.patch"), set by CMake from project(VERSION).
const char* version_string();
}  // namespace eyesim
