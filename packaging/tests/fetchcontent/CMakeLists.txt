# The consumer example on a bmds source tree instead of an installed package: FetchContent of
# the checkout (BMDS_SOURCE_DIR; a user would give GIT_REPOSITORY/GIT_TAG instead), whose
# OVERRIDE_FIND_PACKAGE makes the consumer's own find_package(bmds 0.2 CONFIG) take it.
cmake_minimum_required(VERSION 3.25)
project(bmds_fetchcontent_consumer LANGUAGES CXX)

include(FetchContent)
FetchContent_Declare(bmds SOURCE_DIR ${BMDS_SOURCE_DIR} OVERRIDE_FIND_PACKAGE)
FetchContent_MakeAvailable(bmds)
add_subdirectory(${BMDS_SOURCE_DIR}/examples/consumer consumer)
