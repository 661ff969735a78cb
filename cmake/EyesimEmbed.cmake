# eyesim_embed_files(OUT <cpp> HEADER <hpp> FUNCTION <name> FILES <files...>): generate a C++
# source holding the text of the files (cmake/embed_files.cmake), rebuilt when any file changes.
function(eyesim_embed_files)
  cmake_parse_arguments(E "" "OUT;HEADER;FUNCTION;COMMENT" "FILES" ${ARGN})
  # Semicolons would split the list into separate command arguments: pass it "|"-separated.
  string(REPLACE ";" "|" piped "${E_FILES}")
  add_custom_command(
    OUTPUT ${E_OUT}
    COMMAND ${CMAKE_COMMAND} -DOUT=${E_OUT} "-DFILES=${piped}" -DHEADER=${E_HEADER} -DFUNCTION=${E_FUNCTION}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${E_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "${E_COMMENT}"
    VERBATIM)
endfunction()
