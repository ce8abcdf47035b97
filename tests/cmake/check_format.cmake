# Fails when a tracked C/C++ source of ours differs from what clang-format makes of it with the
# committed .clang-format. Generated golden headers (tests/golden) and test data stay as written.
#   cmake -DSOURCE_DIR=<repo> -DCLANG_FORMAT=<exe> -DGIT=<exe> -P check_format.cmake
# Other clang-format versions format some constructs differently: only 14 (Debian 12) decides.
execute_process(COMMAND "${CLANG_FORMAT}" --version OUTPUT_VARIABLE version)
if(NOT version MATCHES "version 14\\.")
  message("SKIP: ${CLANG_FORMAT} is not clang-format 14: ${version}")
  return()
endif()
execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" ls-files -- "*.cpp" "*.hpp" "*.h" "*.c"
                OUTPUT_VARIABLE files ERROR_VARIABLE why RESULT_VARIABLE rc
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)  # e.g. a checkout owned by another user ("dubious ownership")
  message("SKIP: git cannot list the sources of ${SOURCE_DIR}: ${why}")
  return()
endif()
string(REPLACE "\n" ";" files "${files}")
list(FILTER files EXCLUDE REGEX "^tests/(golden|data)/")
list(LENGTH files checked)
if(checked EQUAL 0)
  message(FATAL_ERROR "no sources found to check")
endif()
# One clang-format process for all of them (one per file costs ~0.1 s of CPU each); only when
# that fails, one per file to name the unformatted ones.
list(TRANSFORM files PREPEND "${SOURCE_DIR}/" OUTPUT_VARIABLE paths)
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror ${paths}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
set(unformatted "")
if(NOT rc EQUAL 0)
  foreach(file IN LISTS files)
    execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror "${SOURCE_DIR}/${file}"
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT rc EQUAL 0)
      list(APPEND unformatted "${file}")
    endif()
  endforeach()
  if(NOT unformatted)
    message(FATAL_ERROR "clang-format failed on the sources together but on none alone")
  endif()
endif()
if(unformatted)
  list(JOIN unformatted "\n  " listed)
  message(FATAL_ERROR "not formatted with .clang-format (run clang-format -i on them):\n  ${listed}")
endif()
message(STATUS "${checked} sources match .clang-format")
