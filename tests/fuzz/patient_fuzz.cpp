// libFuzzer target for the patient loader and validator (clinical/src/patient.cpp): any bytes must
// either parse or throw InputError — no crash, hang or sanitizer report — and whatever parses must
// round-trip exactly through patient_to_json.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "eyesim/clinical/patient.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const eyesim::clinical::Patient p = eyesim::clinical::parse_patient_json(text);
    const std::string canonical = eyesim::clinical::patient_to_json(p);
    const eyesim::clinical::Patient q = eyesim::clinical::parse_patient_json(canonical);
    if (!(p == q) || eyesim::clinical::patient_to_json(q) != canonical) std::abort();
  } catch (const eyesim::InputError&) {
  }
  return 0;
}
