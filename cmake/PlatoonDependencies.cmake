# Every third-party package the project uses, found once here (Debian 12 packages; scripts/install_deps.sh).
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Random123 is header-only and ships no CMake config.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
add_library(Random123::Random123 INTERFACE IMPORTED)
target_include_directories(Random123::Random123 SYSTEM INTERFACE ${RANDOM123_INCLUDE_DIR})

if(PLATOON_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
endif()

set(PLATOON_HAVE_MPI OFF)
if(PLATOON_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(PLATOON_HAVE_MPI ON)
elseif(PLATOON_MPI STREQUAL "AUTO")
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(PLATOON_HAVE_MPI ON)
  endif()
endif()
message(STATUS "platoon: MPI support ${PLATOON_HAVE_MPI}")
