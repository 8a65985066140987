# vantage_embed_files(<target> BASE_DIR <dir> FILES <files...>)
# Generates a source file holding the text of <files> (paths relative to BASE_DIR) and adds
# it to <target>. The generated file is rebuilt when any embedded file changes. Used to ship
# configs/ inside the binary so that `vantage run` works with no files around.
function(vantage_embed_files target)
  cmake_parse_arguments(ARG "" "BASE_DIR" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cpp)
  set(relative)
  foreach(f ${ARG_FILES})
    file(RELATIVE_PATH rel ${ARG_BASE_DIR} ${f})
    list(APPEND relative ${rel})
  endforeach()
  # A CMake list would be split into several shell words; pass it comma-separated.
  string(REPLACE ";" "," relative_arg "${relative}")
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DBASE_DIR=${ARG_BASE_DIR} -DFILES=${relative_arg} -DOUTPUT=${out}
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFilesScript.cmake
    DEPENDS ${ARG_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedFilesScript.cmake
    COMMENT "Embedding configuration files" VERBATIM)
  target_sources(${target} PRIVATE ${out})
endfunction()
