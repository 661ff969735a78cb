# libeyesim_web: the HTTP server of `eyesim serve` (docs/api.md). The only user of cpp-httplib,
# through Debian's pkg-config target (its -D flags are ABI-relevant: debian-deps.md §3d).
# Every file under web/ui/ is compiled into the library (no file is read from disk at run time for
# the UI); CONFIGURE_DEPENDS re-globs when files are added or removed.
file(GLOB_RECURSE EYESIM_UI_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui/*)
list(SORT EYESIM_UI_FILES)
set(EMBEDDED_UI_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_ui.cpp)
string(REPLACE ";" "|" EYESIM_UI_FILES_PIPED "${EYESIM_UI_FILES}")
# With Debian's esbuild (scripts/setup installs it), the JavaScript modules are embedded as one
# file (cmake/bundle_ui.cmake): a first page load is then one request round for the code instead of
# three (the browser opens 6 connections per server; docs/benchmarks.md §first page load). Without
# esbuild, or with -DEYESIM_UI_BUNDLE=OFF, the modules are embedded as they are.
find_program(EYESIM_ESBUILD esbuild)
if(EYESIM_ESBUILD)
  option(EYESIM_UI_BUNDLE "Embed the web UI's JavaScript as one esbuild bundle" ON)
else()
  set(EYESIM_UI_BUNDLE OFF)
endif()
if(EYESIM_UI_BUNDLE)
  set(ui_stage ${CMAKE_CURRENT_BINARY_DIR}/ui-bundled)
  set(ui_staged ${ui_stage}/js/app.js)
  foreach(f IN LISTS EYESIM_UI_FILES)
    file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR}/ui ${f})
    if(NOT rel MATCHES "^js/")
      list(APPEND ui_staged ${ui_stage}/${rel})
    endif()
  endforeach()
  list(SORT ui_staged)
  string(REPLACE ";" "|" ui_staged_piped "${ui_staged}")
  add_custom_command(
    OUTPUT ${ui_staged}
    COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/ui -DOUT=${ui_stage} -DESBUILD=${EYESIM_ESBUILD}
            "-DFILES=${EYESIM_UI_FILES_PIPED}" -P ${PROJECT_SOURCE_DIR}/cmake/bundle_ui.cmake
    DEPENDS ${EYESIM_UI_FILES} ${PROJECT_SOURCE_DIR}/cmake/bundle_ui.cmake
    COMMENT "Bundling the web UI's modules (esbuild)"
    VERBATIM)
  set(ui_embed_base ${ui_stage})
  set(ui_embed_files ${ui_staged})
  set(ui_embed_piped ${ui_staged_piped})
else()
  set(ui_embed_base ${CMAKE_CURRENT_SOURCE_DIR}/ui)
  set(ui_embed_files ${EYESIM_UI_FILES})
  set(ui_embed_piped ${EYESIM_UI_FILES_PIPED})
endif()
add_custom_command(
  OUTPUT ${EMBEDDED_UI_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_UI_CPP} -DBASE=${ui_embed_base} "-DFILES=${ui_embed_piped}"
          -DHEADER=embedded_ui.hpp -DFUNCTION=embedded_ui_files -P ${PROJECT_SOURCE_DIR}/cmake/embed_binary.cmake
  DEPENDS ${ui_embed_files} ${PROJECT_SOURCE_DIR}/cmake/embed_binary.cmake
  COMMENT "Embedding the web UI (web/ui/)"
  VERBATIM)

add_library(eyesim_web
  src/server.cpp
  src/errors.cpp
  src/request.cpp
  src/routes_patients.cpp
  src/routes_compute.cpp
  src/routes_plan_fit.cpp
  src/static_files.cpp
  src/response.cpp
  src/patient_store.cpp
  src/patient_list.cpp
  src/first_view.cpp
  ${EMBEDDED_UI_CPP})
target_include_directories(eyesim_web
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# zlib (Debian's zlib1g-dev, already required by cpp-httplib): the UI files are sent gzip-compressed
# (src/response.hpp).
find_package(ZLIB REQUIRED)
target_link_libraries(eyesim_web
  PUBLIC eyesim_clinical
  PRIVATE eyesim_reports eyesim_render PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads ZLIB::ZLIB)
target_compile_options(eyesim_web PRIVATE ${EYESIM_WARNINGS})
