// The list page as HTML. Keep the markup identical to js/pages/patients.js (its patientsPage and
// fill()): the page adopts these elements as they are, and the browser test compares the two.
#include "eyesim/web/first_view.hpp"

#include <stdexcept>

namespace eyesim::web {

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (const char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string patient_list_page_html(const std::vector<PatientListEntry>& patients) {
  std::string h;
  h.reserve(1024 + 640 * patients.size());
  h += "<div class=\"patients-page first-view\"><h1>Patients</h1><div class=\"list-tools\">"
       "<label for=\"patient-search\">Search<input type=\"search\" id=\"patient-search\" value=\"\" "
       "placeholder=\"id, name or diagnosis\" aria-controls=\"patient-table\"></label>"
       "<button class=\"primary\" type=\"button\">New patient\u2026</button><span class=\"muted\" aria-live=\"polite\">";
  h += std::to_string(patients.size()) + (patients.size() == 1 ? " patient" : " patients");
  h += "</span></div><table class=\"patients\" id=\"patient-table\"><thead><tr><th scope=\"col\">Patient</th>"
       "<th scope=\"col\">Diagnosis</th><th scope=\"col\"><span class=\"muted\">Actions</span></th></tr></thead><tbody>";
  for (const PatientListEntry& p : patients) {
    // Store ids are [A-Za-z0-9._-] only (PatientStore::valid_id): encodeURIComponent leaves them
    // as they are, so the link is the id itself (escaped all the same).
    const std::string id = html_escape(p.id);
    const std::string href = "#/patient/" + id;
    h += "<tr data-id=\"" + id + "\"><td elementtiming=\"patient-list\"><a href=\"" + href + "\">" +
         html_escape(p.name.empty() ? p.id : p.name) + "</a><div class=\"muted\">" + id + "</div></td><td>" +
         html_escape(p.summary) + "</td><td class=\"actions\"><a class=\"button\" href=\"" + href +
         "\" aria-label=\"Open " + id + "\">Open</a> <button type=\"button\" data-action=\"duplicate\" aria-label=\"Duplicate " +
         id + "\">Duplicate</button> <button type=\"button\" data-action=\"delete\" aria-label=\"Delete " + id +
         "\">Delete</button></td></tr>";
  }
  h += "</tbody></table></div>";
  return h;
}

std::string index_with_first_view(std::string_view index_html, std::string_view first_view) {
  const size_t at = index_html.find(kFirstViewMarker);
  if (at == std::string_view::npos) throw std::invalid_argument("index.html has no " + std::string(kFirstViewMarker) + " marker");
  std::string out;
  out.reserve(index_html.size() + first_view.size());
  out.append(index_html.substr(0, at)).append(first_view).append(index_html.substr(at + kFirstViewMarker.size()));
  return out;
}

}  // namespace eyesim::web
