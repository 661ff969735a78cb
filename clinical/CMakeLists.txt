file(GLOB EYESIM_PATIENT_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/patients/*.json)
set(EMBEDDED_PATIENTS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_patients.cpp)
# Semicolons would split the list into separate command arguments: pass it "|"-separated.
string(REPLACE ";" "|" EYESIM_PATIENT_FILES_PIPED "${EYESIM_PATIENT_FILES}")
add_custom_command(
  OUTPUT ${EMBEDDED_PATIENTS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_PATIENTS_CPP} "-DFILES=${EYESIM_PATIENT_FILES_PIPED}"
          -DHEADER=embedded_patients.hpp -DFUNCTION=embedded_patient_files
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${EYESIM_PATIENT_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding example patients"
  VERBATIM)

add_library(eyesim_clinical
  src/patient.cpp
  src/patient_eyes.cpp
  src/hess.cpp
  src/validation.cpp
  ${EMBEDDED_PATIENTS_CPP})
target_include_directories(eyesim_clinical
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(eyesim_clinical PUBLIC eyesim_engine PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(eyesim_clinical PRIVATE ${EYESIM_WARNINGS})
