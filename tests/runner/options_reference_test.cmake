# A generated reference section of a doc must equal what vantage prints (issue 13): the
# references are generated from the option declarations, never edited by hand.
#   docs/configs.md     between "<!-- BEGIN options reference -->" and its END: `vantage options --markdown`
#   docs/simulation.md  between "<!-- BEGIN world reference -->" and its END: `... --markdown --world`
#   cmake -DVANTAGE=<binary> -DDOC=<doc> [-DMARKER="world reference" -DEXTRA_ARG=--world]
#         -P options_reference_test.cmake
if(NOT DEFINED MARKER)
  set(MARKER "options reference")
endif()
execute_process(COMMAND ${VANTAGE} options --markdown ${EXTRA_ARG}
                OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vantage options --markdown ${EXTRA_ARG} failed (${rc})")
endif()
file(READ ${DOC} doc)
set(begin_marker "<!-- BEGIN ${MARKER} -->\n")
set(end_marker "<!-- END ${MARKER} -->")
string(FIND "${doc}" "${begin_marker}" begin)
string(FIND "${doc}" "${end_marker}" end)
if(begin EQUAL -1 OR end EQUAL -1)
  message(FATAL_ERROR "${DOC}: the markers '${begin_marker}' and '${end_marker}' are missing")
endif()
string(LENGTH "${begin_marker}" begin_length)
math(EXPR start "${begin} + ${begin_length}")
math(EXPR length "${end} - ${start}")
string(SUBSTRING "${doc}" ${start} ${length} committed)
if(NOT committed STREQUAL generated)
  string(REPLACE " " "_" stem "${MARKER}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${stem}.generated.md "${generated}")
  message(FATAL_ERROR "${DOC} is not current: regenerate its ${MARKER} with "
                      "scripts/update_options_reference.sh (generated text: "
                      "${CMAKE_CURRENT_BINARY_DIR}/${stem}.generated.md)")
endif()
message(STATUS "${DOC}: ${MARKER} is current")
