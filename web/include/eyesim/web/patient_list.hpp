#pragma once
/// The patient list of the store as `GET /api/patients` answers it (docs/api.md §Patients) and as
/// the first view of `GET /` shows it (first_view.hpp): one entry per stored patient, its name and
/// the clinical one-line summary (clinical::summarize_patient), filtered by a search text.
#include <string>
#include <string_view>
#include <vector>

#include "eyesim/web/patient_store.hpp"

namespace eyesim::web {

struct PatientListEntry {
  std::string id;       ///< the store id ([A-Za-z0-9][A-Za-z0-9._-]{0,63}, PatientStore::valid_id)
  std::string version;  ///< PatientStore::content_version of the file (the ETag)
  std::string name;     ///< the patient's "name"; empty if the file does not parse
  std::string summary;  ///< clinical::summarize_patient; empty if the file does not parse
  std::string error;    ///< the parser's message for a file that no longer parses; empty if it does
};

/// The store's patients in id order whose id, name or summary contains `query` (ASCII
/// case-insensitive; an empty query lists all). Parses every file (one parse_patient_json each,
/// ~40 µs for an example patient). A hand-edited file that does not parse is listed with `error`
/// set, never hidden; a file deleted meanwhile is left out. Never throws but std::bad_alloc.
std::vector<PatientListEntry> list_store_patients(const PatientStore& store, std::string_view query);

}  // namespace eyesim::web
