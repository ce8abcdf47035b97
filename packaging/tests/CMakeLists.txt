# Tests of what ships (docs/packaging.md): the install tree (one per ctest run, the fixture
# bmds_prefix), the consumer example built against it natively and for Cortex-M4F under QEMU
# with the in-tree firmware example's output, the consumer on the source tree (FetchContent),
# and the Debian packages, built once and compared with the prefix file by file. Each consumer
# build is from scratch; nothing here rebuilds the project.
set(_dir ${CMAKE_CURRENT_BINARY_DIR})
set(_expected ${PROJECT_SOURCE_DIR}/toolchains/firmware_example/expected_output.txt)
set(_consumer ${PROJECT_SOURCE_DIR}/examples/consumer)
set(_m4f ${PROJECT_SOURCE_DIR}/toolchains/arm-none-eabi-cortex-m4f.cmake)
set(_trees -DBMDS_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DBMDS_BINARY_DIR=${PROJECT_BINARY_DIR})
if(TARGET bmds_python)
  list(APPEND _trees -DPYTHON=${Python3_EXECUTABLE})
endif()

add_test(NAME package_install_prefix
  COMMAND ${CMAKE_COMMAND} ${_trees} -DPREFIX=${_dir}/prefix -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_prefix.cmake)
set_tests_properties(package_install_prefix PROPERTIES FIXTURES_SETUP bmds_prefix LABELS package)

function(bmds_add_consumer_test name)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DEXPECTED=${_expected} ${ARGN}
                                -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: " TIMEOUT 300
                                          LABELS package)
endfunction()
bmds_add_consumer_test(consumer_native_matches_firmware_example
  -DSOURCE=${_consumer} -DBUILD=${_dir}/consumer-native -DPREFIX=${_dir}/prefix)
bmds_add_consumer_test(consumer_cortex_m4f_matches_firmware_example
  -DSOURCE=${_consumer} -DBUILD=${_dir}/consumer-m4f -DPREFIX=${_dir}/prefix -DTOOLCHAIN=${_m4f})
set_tests_properties(consumer_native_matches_firmware_example
                     consumer_cortex_m4f_matches_firmware_example
                     PROPERTIES FIXTURES_REQUIRED bmds_prefix)
# No install: the source tree through FetchContent, generating with this build's tool.
bmds_add_consumer_test(consumer_fetchcontent_matches_firmware_example
  -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/fetchcontent -DBUILD=${_dir}/consumer-fetchcontent
  -DPROGRAM=consumer/controller -DBUILD_TARGET=controller
  "-DEXTRA=-DBMDS_SOURCE_DIR=${PROJECT_SOURCE_DIR}|-DBMDS_CODEGEN_EXECUTABLE=$<TARGET_FILE:bmds>")

# The Debian package, unpacked into a folder (no root, nothing installed on the machine): its
# files must be the prefix's, so the consumer tests above cover it.
add_test(NAME package_deb
  COMMAND ${CMAKE_COMMAND} ${_trees} -DCPACK=${CMAKE_CPACK_COMMAND} -DOUT=${_dir}/deb
          -DPREFIX=${_dir}/prefix -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/deb_package.cmake)
# COST: the longest package test (cpack), started first by ctest -j in a clean checkout.
set_tests_properties(package_deb PROPERTIES FIXTURES_REQUIRED bmds_prefix LABELS package
                                            SKIP_REGULAR_EXPRESSION "SKIP: " TIMEOUT 300 COST 100)

add_test(NAME package_model_component
  COMMAND ${CMAKE_COMMAND} -DPREFIX=${_dir}/prefix -DBUILD=${_dir}/model-component
          -DMODEL=${_consumer}/arm.json -DTOOLCHAIN=${_m4f}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/model_component_test.cmake)
set_tests_properties(package_model_component PROPERTIES FIXTURES_REQUIRED bmds_prefix
                                                        LABELS package TIMEOUT 300)
