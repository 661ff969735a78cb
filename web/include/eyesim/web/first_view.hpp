#pragma once
/// The server-rendered first view of the browser UI (docs/benchmarks.md, session 8): `GET /` answers
/// index.html with the store's patient list already in it, in the markup web/ui/js/pages/patients.js
/// builds, so the rows are painted with the page's first contentful paint instead of after the
/// bundle, the list request and the JS that builds them; the page's script then adopts that DOM.
/// Rendered per request (the store may change between loads; nothing is cached).
#include <string>
#include <string_view>
#include <vector>

#include "eyesim/web/patient_list.hpp"

namespace eyesim::web {

/// The marker index.html carries inside <main> where the first view goes.
inline constexpr std::string_view kFirstViewMarker = "<!--first-view-->";

/// `text` with &, <, >, " and ' replaced by their character references: safe as HTML text and as
/// a double- or single-quoted attribute value. Other bytes (UTF-8 included) are copied as they are.
std::string html_escape(std::string_view text);

/// The list page of web/ui/js/pages/patients.js (heading, search field, "New patient…" button,
/// count, the table with one row per entry: name linking to #/patient/<id> and the id, the summary,
/// Open / Duplicate / Delete) as HTML, wrapped in <div class="patients-page first-view">, every text
/// and attribute value HTML-escaped. The first cell of each row carries
/// elementtiming="patient-list" (the browser test's paint time). Never throws but std::bad_alloc.
std::string patient_list_page_html(const std::vector<PatientListEntry>& patients);

/// `index_html` with its first kFirstViewMarker replaced by `first_view`. Throws
/// std::invalid_argument if `index_html` has no marker.
std::string index_with_first_view(std::string_view index_html, std::string_view first_view);

}  // namespace eyesim::web
