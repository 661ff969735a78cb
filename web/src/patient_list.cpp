#include "eyesim/web/patient_list.hpp"

#include <algorithm>
#include <cctype>

#include "errors.hpp"
#include "eyesim/clinical/catalogue.hpp"
#include "eyesim/clinical/patient.hpp"

namespace eyesim::web {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

std::vector<PatientListEntry> list_store_patients(const PatientStore& store, std::string_view query) {
  const std::string q = lower(std::string(query));
  std::vector<PatientListEntry> out;
  for (const std::string& id : store.ids()) {
    const auto stored = store.get(id);
    if (!stored) continue;  // deleted meanwhile
    PatientListEntry entry{id, stored->version, {}, {}, {}};
    try {
      const clinical::Patient p = clinical::parse_patient_json(stored->text);
      entry.name = p.name;
      entry.summary = clinical::summarize_patient(p);
    } catch (const InputError& e) {
      entry.error = e.what();  // a hand-edited file that no longer parses: shown, not hidden
    }
    if (!q.empty() && lower(id + "\n" + entry.name + "\n" + entry.summary).find(q) == std::string::npos) continue;
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace eyesim::web
