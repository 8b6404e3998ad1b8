# LBM fluid core: static library lbm_core (no DEM dependency) and the Python module lbmcore.
option(LBM_NATIVE "Compile lbm_core with -march=native (not portable)" OFF)
option(LBM_SINGLE "Store the populations in single precision (float; arithmetic stays double): half the memory and traffic, accuracy in plugins/lbm/README.md" OFF)
set(LBM_MARCH "x86-64-v2" CACHE STRING "-march for lbm_core when LBM_NATIVE is OFF (x86-64-v2: SSE4.2; x86-64-v3: AVX2+FMA; x86-64-v4: AVX-512)")

add_library(lbm_core STATIC
  src/fluid.cpp
  src/checkpoint.cpp
  src/particle_flagging.cpp
  src/sphere_links.cpp
  src/sphere_boundary.cpp
  src/per_node_links.cpp
  src/refill.cpp
  src/bandwidth.cpp
  src/kernel_isa.cpp)
target_include_directories(lbm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(lbm_core PUBLIC cxx_std_17)
set_target_properties(lbm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(lbm_core PUBLIC OpenMP::OpenMP_CXX)
if(LBM_SINGLE)
  # PUBLIC: every user of the headers (binding, YADE engine, LIGGGHTS fix) sees the same pop_t
  target_compile_definitions(lbm_core PUBLIC LBM_SINGLE)
endif()
if(LBM_NATIVE)
  target_compile_options(lbm_core PRIVATE -O3 -march=native)
else()
  target_compile_options(lbm_core PRIVATE -O3 -march=${LBM_MARCH})
endif()
# no errno from sqrt, no FP traps: lets the compiler if-convert and vectorise (values unchanged)
target_compile_options(lbm_core PRIVATE -Wall -Wextra -Wno-psabi -fno-math-errno -fno-trapping-math)

if(LBM_BUILD_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(lbmcore python/lbmcore.cpp)
  target_link_libraries(lbmcore PRIVATE lbm_core)
  target_compile_definitions(lbmcore PRIVATE LBMCORE_VERSION="${IMMERSED_GIT_VERSION}")
  set_target_properties(lbmcore PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
endif()
