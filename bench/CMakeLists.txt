# Google Benchmark executables; never part of the test run's pass/fail (docs/benchmarks.md).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE eyesim_engine benchmark::benchmark)
add_executable(bench_innervation bench_innervation.cpp)
target_link_libraries(bench_innervation PRIVATE eyesim_engine benchmark::benchmark)
add_executable(bench_clinical bench_clinical.cpp)
target_link_libraries(bench_clinical PRIVATE eyesim_reports eyesim_clinical benchmark::benchmark)
add_executable(bench_dynamics bench_dynamics.cpp)
target_link_libraries(bench_dynamics PRIVATE eyesim_validation benchmark::benchmark)
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE eyesim_clinical eyesim_render benchmark::benchmark)
add_executable(bench_loop bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE eyesim_loop benchmark::benchmark)
# Load bench of the server (issue 14): concurrent clients against a loopback server, round-trip percentiles.
add_executable(bench_web bench_web.cpp)
target_link_libraries(bench_web PRIVATE eyesim_web eyesim_clinical PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
# Fit of a patient to a measured Hess chart (issue 16): 12 parameters, 34 targets, 4 starts.
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE eyesim_clinical benchmark::benchmark)
# Issue 16 part 2: plan_surgery and eyesim batch.
add_executable(bench_plan bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE eyesim_clinical benchmark::benchmark)
# Where one Hess request, batch line and anatomy frame spend their CPU (issues 14 and 16, speed).
add_executable(bench_request_parts bench_request_parts.cpp)
target_link_libraries(bench_request_parts PRIVATE eyesim_clinical eyesim_render benchmark::benchmark nlohmann_json::nlohmann_json)
# What GET / costs the server per request with the first view (list, HTML, gzip; issue 14, session 8).
add_executable(bench_first_view bench_first_view.cpp)
target_include_directories(bench_first_view PRIVATE ${PROJECT_SOURCE_DIR}/web/src)
target_link_libraries(bench_first_view PRIVATE eyesim_web benchmark::benchmark)
