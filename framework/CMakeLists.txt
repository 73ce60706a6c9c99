add_library(slosh_framework STATIC
  src/build_info.cpp
  src/case.cpp
  src/error.cpp
  src/hdf5.cpp
  src/kernel.cpp
  src/log.cpp
  src/quantities.cpp
  src/schema.cpp
  src/series.cpp
  src/snapshot.cpp
  src/state.cpp
)
add_library(slosh::framework ALIAS slosh_framework)
target_include_directories(slosh_framework PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(slosh_framework SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(slosh_framework PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
                      OpenMP::OpenMP_CXX ${HDF5_C_LIBRARIES})
target_compile_definitions(slosh_framework PUBLIC ${HDF5_DEFINITIONS})

# Which build this is (framework/include/slosh/framework/build_info.hpp). The configuration's
# part is written now; the commit's at every build, by a target that rewrites its header only
# when the commit or the tree's state changed.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _slosh_bt)
set(SLOSH_BUILD_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_slosh_bt}}")
if(SLOSH_NATIVE)
  string(APPEND SLOSH_BUILD_FLAGS " -march=native")
endif()
if(SLOSH_SANITIZE)
  string(APPEND SLOSH_BUILD_FLAGS " -fsanitize=address,undefined")
endif()
string(STRIP "${SLOSH_BUILD_FLAGS}" SLOSH_BUILD_FLAGS)
string(REGEX REPLACE " +" " " SLOSH_BUILD_FLAGS "${SLOSH_BUILD_FLAGS}")
if(HDF5_C_LIBRARY_hdf5 MATCHES "\\.a$" OR HDF5_C_LIBRARIES MATCHES "libhdf5[^;/]*\\.a")
  set(SLOSH_HDF5_LINK static)
else()
  set(SLOSH_HDF5_LINK shared)
endif()
set(_slosh_gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
configure_file(src/build_config.hpp.in "${_slosh_gen}/slosh/framework/build_config.hpp" @ONLY)
find_package(Git QUIET)
add_custom_target(slosh_git_info
  COMMAND "${CMAKE_COMMAND}" -D "SOURCE_DIR=${PROJECT_SOURCE_DIR}"
          -D "OUT=${_slosh_gen}/slosh/framework/git_info.hpp" -D "GIT=${GIT_EXECUTABLE}"
          -P "${PROJECT_SOURCE_DIR}/cmake/git_info.cmake"
  BYPRODUCTS "${_slosh_gen}/slosh/framework/git_info.hpp"
  VERBATIM)
add_dependencies(slosh_framework slosh_git_info)
target_include_directories(slosh_framework PRIVATE "${_slosh_gen}")
