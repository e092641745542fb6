# Writes docs/reference/types.md from the in-tree plugins' declarations
# (`cmake --build build --target alula_type_reference`); ctest
# CliSdk.TheTypeReferenceMatchesTheDeclarations fails while it is out of date.
# Arguments: -DALULA=<alula binary> -DOUT=<file>
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=ALULA_PLUGIN_PATH ${ALULA} describe
                        --all --format markdown
                OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "alula describe --all failed (${rc})")
endif()
