add_library(slosh_mps STATIC
  src/amg.cpp
  src/frame_force.cpp
  src/mps_module.cpp
  src/neighbours.cpp
  src/operators.cpp
  src/options.cpp
  src/particles.cpp
  src/ppe.cpp
  src/scene.cpp
  src/weight.cpp
)
add_library(slosh::mps ALIAS slosh_mps)
target_include_directories(slosh_mps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_mps PUBLIC slosh::framework)
