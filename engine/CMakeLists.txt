file(GLOB EYESIM_MODEL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/*.json)
set(EMBEDDED_MODELS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cpp)
eyesim_embed_files(OUT ${EMBEDDED_MODELS_CPP} HEADER embedded_models.hpp FUNCTION embedded_model_files COMMENT "Embedding model files" FILES ${EYESIM_MODEL_FILES})

configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)

add_library(eyesim_engine
  src/errors.cpp
  src/frames.cpp
  src/curves.cpp
  src/muscle_curves.cpp
  src/muscle.cpp
  src/muscle_path.cpp
  src/orbital_tissue.cpp
  src/eye_model.cpp
  src/model_io.cpp
  src/statics.cpp
  src/metabolics.cpp
  src/box_qp.cpp
  src/innervation.cpp
  src/innervation_ipopt.cpp
  src/validation.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  ${EMBEDDED_MODELS_CPP})
target_include_directories(eyesim_engine
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(eyesim_engine
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::IPOPT)
target_compile_options(eyesim_engine PRIVATE ${EYESIM_WARNINGS})
